// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A controlled stop: from the current setpoint's velocity to rest along a straight line in
// pose space, every axis reaching zero at the same time, the most loaded axis at its
// deceleration limit. Used for abort, watchdog and e-stop.

#include "trajectory/setpoint.hpp"

namespace nacelle::trajectory {

class StopGenerator {
 public:
  /// `deceleration_limit` (m/s², m/s², rad/s²) per axis, all positive.
  explicit StopGenerator(const planar::Pose& deceleration_limit) : limit_(deceleration_limit) {}

  /// Start stopping from `from`; its acceleration is ignored (the stop sets its own).
  void start(const CartesianSetpoint& from);

  /// Advance by dt (s). RT-safe.
  const CartesianSetpoint& step(double dt);

  bool stopped() const { return remaining_ <= 0.0; }
  /// Time the stop takes from start (s).
  double duration() const { return duration_; }

 private:
  planar::Pose limit_;
  CartesianSetpoint setpoint_;
  planar::Pose deceleration_ = planar::Pose::Zero();
  double duration_ = 0.0, remaining_ = 0.0;
};

}  // namespace nacelle::trajectory
