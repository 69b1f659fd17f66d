// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's motors as a physical simulation: the five-bar of core/plant (rigid or with the
// configuration's compliant loop) advances one period at every write, so the RT loop's clock
// is the robot's clock.

#include "drives/motor_interface.hpp"
#include "plant/five_bar_plant.hpp"

namespace nacelle::drives {

class SimulatedDextarMotors final : public MotorInterface {
 public:
  SimulatedDextarMotors(const five_bar::FiveBarModel& model,
                        const plant::FiveBarPlantParameters& parameters, double period,
                        const five_bar::Point& start)
      : plant_(model, parameters, period) {
    healthy_ = plant_.reset(start);
  }

  MotorReadout read() override { return {plant_.measuredAngles(), healthy_}; }

  void write(const five_bar::Joints& torque, bool enabled) override {
    if (healthy_) healthy_ = plant_.step(enabled ? torque : five_bar::Joints::Zero());
  }

  bool truePlatform(five_bar::Point& platform) const override {
    platform = plant_.state().x;
    return healthy_;
  }

  const plant::FiveBarPlant& plant() const { return plant_; }

 private:
  plant::FiveBarPlant plant_;
  bool healthy_ = true;
};

}  // namespace nacelle::drives
