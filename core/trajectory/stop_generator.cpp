// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/stop_generator.hpp"

#include <algorithm>
#include <cmath>

namespace nacelle::trajectory {

void StopGenerator::start(const CartesianSetpoint& from) {
  setpoint_ = from;
  duration_ = 0.0;
  for (int axis = 0; axis < 3; ++axis)
    duration_ = std::max(duration_, std::abs(from.velocity[axis]) / limit_[axis]);
  deceleration_ = duration_ > 0.0 ? planar::Pose(-from.velocity / duration_) : planar::Pose::Zero();
  remaining_ = duration_;
  setpoint_.acceleration = deceleration_;
}

const CartesianSetpoint& StopGenerator::step(double dt) {
  if (remaining_ <= 0.0) {
    setpoint_.velocity.setZero();
    setpoint_.acceleration.setZero();
    return setpoint_;
  }
  const double h = std::min(dt, remaining_);
  const planar::Pose next_velocity = setpoint_.velocity + deceleration_ * h;
  setpoint_.pose += 0.5 * (setpoint_.velocity + next_velocity) * h;
  setpoint_.velocity = next_velocity;
  remaining_ -= dt;
  if (remaining_ <= 0.0) {
    setpoint_.velocity.setZero();
    setpoint_.acceleration.setZero();
  } else {
    setpoint_.acceleration = deceleration_;
  }
  return setpoint_;
}

}  // namespace nacelle::trajectory
