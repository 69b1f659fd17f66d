// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/cartesian_move.hpp"

#include <algorithm>

namespace nacelle::trajectory {

CartesianSetpoint CartesianMove::at(double t) const {
  const ProfilePoint p = profile_.at(t);
  const planar::Pose delta = to_ - from_;
  return {from_ + p.s * delta, p.s_dot * delta, p.s_ddot * delta};
}

const CartesianSetpoint& JogGenerator::step(double dt) {
  if (!(dt > 0.0)) return setpoint_;  // no time passed (a cycle HAL runs to catch up)
  for (int axis = 0; axis < 3; ++axis) {
    const double v = setpoint_.velocity[axis];
    const double dv = std::clamp(target_[axis] - v, -limit_[axis] * dt, limit_[axis] * dt);
    setpoint_.acceleration[axis] = dv / dt;
    setpoint_.velocity[axis] = v + dv;
    setpoint_.pose[axis] += 0.5 * (v + setpoint_.velocity[axis]) * dt;
  }
  return setpoint_;
}

}  // namespace nacelle::trajectory
