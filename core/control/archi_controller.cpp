// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/archi_controller.hpp"

#include <cassert>
#include <cmath>
#include <cstring>
#include <numbers>

#include "robots/friction.hpp"

namespace nacelle::control {
namespace {

using friction::smoothSign;

int index(Strategy s) {
  return static_cast<int>(s);
}

}  // namespace

ArchiController::ArchiController(const archi::ArchiModel& nominal,
                                 const ArchiControlSettings& settings)
    : model_(nominal),
      dynamics_(nominal),
      forward_(nominal),
      settings_(settings),
      two_arm_(settings.preload),
      strategies_{&two_arm_, &min2_, &min_inf_} {
  // strategies_ is indexed by Strategy, so step() needs no virtual call to find one.
  for (int k = 0; k < distribution::kStrategyCount; ++k)
    assert(index(strategies_[static_cast<std::size_t>(k)]->strategy()) == k);
  setGains(settings.natural_frequency, settings.damping_ratio);
}

void ArchiController::setGains(double natural_frequency, double damping_ratio) {
  const double omega = 2.0 * std::numbers::pi * natural_frequency;
  kp_ = omega * omega;
  kd_ = 2.0 * damping_ratio * omega;
}

bool ArchiController::reset(const DriveVector& measured_position) {
  const archi::ForwardSolution s = forward_.leastSquares(measured_position, std::nullopt);
  if (s.status == archi::ForwardStatus::kNoSolution) return false;
  estimate_ = s.pose;
  warm_.valid = false;
  blend_elapsed_ = blend_time_ = 0.0;
  previous_ = selected_;
  return true;
}

void ArchiController::selectStrategy(Strategy strategy, double blend_time) {
  if (strategy == selected_) return;
  // Blending from wherever the current blend is would need a third set of forces; starting
  // the new blend from the strategy now dominant keeps the applied force continuous enough
  // and the code plain.
  previous_ = out_.blend >= 0.5 ? selected_ : previous_;
  selected_ = strategy;
  blend_time_ = std::max(0.0, blend_time);
  blend_elapsed_ = 0.0;
}

const ControlOutput& ArchiController::step(const DriveVector& measured_position,
                                           const DriveVector& measured_velocity,
                                           const trajectory::CartesianSetpoint& setpoint) {
  const double period = 1.0 / settings_.rate;
  out_.estimate = forward_.leastSquares(measured_position, estimate_, warm_);
  out_.selected = selected_;
  if (out_.estimate.status == archi::ForwardStatus::kNoSolution || !setpoint.pose.allFinite()) {
    out_.valid = false;
    out_.applied.setZero();
    return out_;
  }
  estimate_ = out_.estimate.pose;
  // The solve's last iterate is the estimate: its trigonometry serves the Jacobians and the
  // velocity-product terms below (two sincos fewer a cycle, the same numbers).
  const bool warm =
      warm_.valid && std::memcmp(warm_.pose.data(), estimate_.data(), sizeof(double) * 3) == 0;
  const double c = warm ? warm_.cos_theta : std::cos(estimate_.z());
  const double s = warm ? warm_.sin_theta : std::sin(estimate_.z());
  const archi::ArchiKinematics& kinematics = dynamics_.kinematics();
  const archi::JacobianParts parts =
      warm ? kinematics.jacobianParts(warm_.jm, c, s) : kinematics.jacobianParts(estimate_, c, s);
  // J_mᵀJ_m factorised once for the velocity estimate and the min-norm map.
  const archi::NormalMatrix normal(parts.jm);
  out_.velocity = archi::ArchiKinematics::nacelleVelocity(normal, parts.jm, measured_velocity);
  out_.error = setpoint.pose - estimate_;
  out_.velocity_error = setpoint.velocity - out_.velocity;

  // Computed torque in Cartesian space: the model's inertia times the corrected acceleration,
  // plus the carriages' velocity-product forces and the identified drive friction.
  const Pose commanded = setpoint.acceleration + kd_ * out_.velocity_error + kp_ * out_.error;
  const DriveVector planned_drive_speed = parts.jm * setpoint.velocity;
  DriveVector friction;
  for (int i = 0; i < 4; ++i)
    friction[i] = model_.viscous_friction * measured_velocity[i] +
                  model_.coulomb_friction * smoothSign(planned_drive_speed[i]);
  out_.wrench =
      dynamics_.taskMass(parts.jm) * commanded +
      parts.jm.transpose() *
          (dynamics_.driveMass() * dynamics_.driveAccelerationBias(estimate_, out_.velocity, c, s) +
           friction);

  blend_elapsed_ += period;
  const double u = blend_time_ > 0.0 ? std::min(1.0, blend_elapsed_ / blend_time_) : 1.0;
  out_.blend = u < 1.0 ? 0.5 - 0.5 * std::cos(std::numbers::pi * u) : 1.0;  // cos π = −1

  // Which strategies to solve: all of them for the comparison, or only those applied. At
  // blend 1 the previous strategy's share is 0 × its forces, so its zero result applies the
  // same forces as its solution would.
  std::array<bool, distribution::kStrategyCount> wanted;
  wanted.fill(!applied_only_);
  wanted[static_cast<std::size_t>(index(selected_))] = true;
  if (out_.blend < 1.0) wanted[static_cast<std::size_t>(index(previous_))] = true;
  unsigned maps = 0;
  if (wanted[static_cast<std::size_t>(index(Strategy::kTwoArmLike))])
    maps |= distribution::kTwoArmMap;
  if (wanted[static_cast<std::size_t>(index(Strategy::kMinEuclideanNorm))] ||
      wanted[static_cast<std::size_t>(index(Strategy::kMinInfinityNorm))])
    maps |= distribution::kMinNormMap;
  const distribution::DriveStatics statics = distribution::archiStatics(parts, maps, &normal);
  for (std::size_t k = 0; k < strategies_.size(); ++k) {
    if (wanted[k]) {
      strategies_[k]->distribute(statics, out_.wrench, out_.strategies[k]);
    } else {
      out_.strategies[k] = distribution::DistributionResult{};
    }
  }

  // Both blended solutions satisfy J_mᵀF = W, so any convex mix of them does too.
  out_.applied = out_.blend * out_.strategies[index(selected_)].forces +
                 (1.0 - out_.blend) * out_.strategies[index(previous_)].forces;
  out_.null_direction = statics.null_direction;
  out_.applied_lambda = statics.null_direction.dot(out_.applied);
  out_.valid = true;
  return out_;
}

}  // namespace nacelle::control
