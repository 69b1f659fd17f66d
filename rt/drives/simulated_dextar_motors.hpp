// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's motors as a physical simulation: the five-bar of core/plant (rigid or with the
// configuration's compliant loop) advances one period at every write, so the RT loop's clock
// is the robot's clock. With the config's simulated homing hardware it has what switch homing
// needs, so that a lab can rehearse its first power-up on the simulation.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "drives/motor_interface.hpp"
#include "plant/five_bar_plant.hpp"
#include "plant/simulated_homing.hpp"

namespace nacelle::drives {

class SimulatedDextarMotors final : public MotorInterface {
 public:
  SimulatedDextarMotors(const five_bar::FiveBarModel& model,
                        const plant::FiveBarPlantParameters& parameters, double period,
                        const five_bar::Point& start, const plant::SimulatedHoming& homing = {})
      : plant_(model, parameters, period), homing_(homing), shift_(homing.encoder_shift) {
    healthy_ = plant_.reset(start);
    const five_bar::Joints q = plant_.measuredAngles();
    previous_ = {q[0], q[1]};
  }

  MotorReadout read() override {
    MotorReadout r{plant_.measuredAngles(), healthy_};
    for (std::size_t i = 0; i < 2; ++i) {
      const double q = r.position[static_cast<Eigen::Index>(i)];
      const std::uint32_t bit = 1u << i;
      if (homing_.switches && q >= homing_.switch_at[i]) r.home_switch |= bit;
      if ((armed_ & bit) != 0) {
        // An index mark between the last reading and this one, either way.
        const double turn = 2.0 * std::numbers::pi;
        const double high = std::max(previous_[i], q), low = std::min(previous_[i], q);
        const double mark =
            homing_.index_at[i] + std::floor((high - homing_.index_at[i]) / turn) * turn;
        if (mark > low && mark <= high) {
          shift_[i] = -mark;
          armed_ &= ~bit;
          r.index_fired |= bit;
          r.index_position[static_cast<Eigen::Index>(i)] = 0.0;
        }
      }
      previous_[i] = q;
      r.position[static_cast<Eigen::Index>(i)] += shift_[i];
    }
    return r;
  }

  void write(const five_bar::Joints& torque, bool enabled) override {
    if (healthy_) healthy_ = plant_.step(enabled ? torque : five_bar::Joints::Zero());
  }

  bool truePlatform(five_bar::Point& platform) const override {
    platform = plant_.state().x;
    return healthy_;
  }

  bool armIndex(int motor) override {
    if (!homing_.index || motor < 0 || motor > 1) return false;
    armed_ |= 1u << motor;
    return true;
  }

  /// New homing hardware, as if the encoders had just powered up.
  void setHoming(const plant::SimulatedHoming& homing) {
    homing_ = homing;
    shift_ = homing.encoder_shift;
    armed_ = 0;
  }

  const plant::FiveBarPlant& plant() const { return plant_; }

 private:
  plant::FiveBarPlant plant_;
  bool healthy_ = true;
  plant::SimulatedHoming homing_;
  std::array<double, 2> shift_{};     ///< rad: what the encoders read off the truth
  std::array<double, 2> previous_{};  ///< rad, true angles at the last read
  std::uint32_t armed_ = 0;
};

}  // namespace nacelle::drives
