// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A point-to-point move of the nacelle in (x, y, θ): a straight line in pose space, timed by a
// motion profile. θ moves by exactly to.θ − from.θ (no wrapping: ARCHI turns without limit).

#include "trajectory/motion_profile.hpp"
#include "trajectory/setpoint.hpp"

namespace nacelle::trajectory {

class CartesianMove {
 public:
  /// A move that stays at the origin: a placeholder to assign over.
  CartesianMove()
      : CartesianMove(planar::Pose::Zero(), planar::Pose::Zero(),
                      MotionProfile(ProfileKind::kQuintic, 1.0)) {}
  CartesianMove(const planar::Pose& from, const planar::Pose& to, const MotionProfile& profile)
      : from_(from), to_(to), profile_(profile) {}

  CartesianSetpoint at(double t) const;

  const planar::Pose& from() const { return from_; }
  const planar::Pose& to() const { return to_; }
  double duration() const { return profile_.duration(); }
  const MotionProfile& profile() const { return profile_; }

 private:
  planar::Pose from_, to_;
  MotionProfile profile_;
};

/// Jog: the nacelle velocity follows a target velocity under an acceleration limit per axis;
/// a zero target brings it to rest.
class JogGenerator {
 public:
  /// `acceleration_limit` (m/s², m/s², rad/s²) per axis.
  explicit JogGenerator(const planar::Pose& acceleration_limit) : limit_(acceleration_limit) {}

  void start(const planar::Pose& pose) {
    setpoint_ = CartesianSetpoint{pose, planar::Pose::Zero(), planar::Pose::Zero()};
    target_.setZero();
  }
  void setTargetVelocity(const planar::Pose& velocity) { target_ = velocity; }
  /// Advance by dt (s) and return the new setpoint.
  const CartesianSetpoint& step(double dt);
  bool atRest() const { return setpoint_.velocity.isZero(0.0) && target_.isZero(0.0); }

 private:
  planar::Pose limit_;
  planar::Pose target_ = planar::Pose::Zero();
  CartesianSetpoint setpoint_;
};

}  // namespace nacelle::trajectory
