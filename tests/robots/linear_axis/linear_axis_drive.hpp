// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The linear axis's one actuator, and its simulation: a carriage of mass m on a rail with
// viscous friction, m ẍ = F − c ẋ, stepped once a period (semi-implicit Euler). RT thread.

#include "drives/actuator_interface.hpp"

namespace nacelle::linear_axis {

struct AxisReadout {
  double position = 0.0;  ///< m
  double velocity = 0.0;  ///< m/s
  bool ready = false;     ///< the amplifier follows its enable
  bool faulted = false;
};

using AxisInterface = drives::ActuatorInterface<AxisReadout, double>;

class SimulatedAxis final : public AxisInterface {
 public:
  SimulatedAxis(double mass, double friction, double period)
      : mass_(mass), friction_(friction), period_(period) {}

  AxisReadout read() override { return {position_, velocity_, enabled_, false}; }
  void write(const double& force, bool enabled) override {
    enabled_ = enabled;
    const double f = enabled ? force : 0.0;
    velocity_ += period_ * (f - friction_ * velocity_) / mass_;
    position_ += period_ * velocity_;
  }

 private:
  double mass_, friction_, period_;
  double position_ = 0.0, velocity_ = 0.0;
  bool enabled_ = false;
};

}  // namespace nacelle::linear_axis
