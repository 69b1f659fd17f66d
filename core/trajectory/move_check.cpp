// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/move_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nacelle::trajectory {

std::string describe(const MoveVerdict& v) {
  char line[256];
  describe(v, line, sizeof line);
  return line;
}

void describe(const MoveVerdict& v, char* line, std::size_t size) {
  switch (v.fault) {
    case MoveFault::kNone:
      std::snprintf(line, size, "move is within every limit");
      break;
    case MoveFault::kBadRequest:
      std::snprintf(line, size, "bad move: %s", v.request_problem);
      break;
    case MoveFault::kPose: {
      char pose[160];
      archi::describe(v.pose_verdict, pose, sizeof pose);
      std::snprintf(line, size, "at t = %.4f s: %s", v.time, pose);
      break;
    }
    case MoveFault::kDriveSpeed:
      std::snprintf(line, size, "at t = %.4f s drive %d needs %.3f m/s, limit %.3f m/s", v.time,
                    v.drive + 1, v.value, v.limit);
      break;
    case MoveFault::kDriveForce:
      std::snprintf(line, size, "at t = %.4f s drive %d needs %.1f N, limit %.1f N", v.time,
                    v.drive + 1, v.value, v.limit);
      break;
  }
}

void MoveChecker::start(const CartesianMove& move,
                        const distribution::ForceDistribution& distribution) {
  move_ = move;
  excitation_mode_ = false;
  distribution_ = &distribution;
  verdict_ = MoveVerdict{};
  done_ = false;
  if (!move.from().allFinite() || !move.to().allFinite()) {
    verdict_.fault = MoveFault::kBadRequest;
    verdict_.request_problem = "a pose has a NaN or infinite coordinate";
    done_ = true;
    return;
  }
  // Below a millisecond (two control periods at 2 kHz) a move is a jump: its speeds and
  // forces overflow to infinities that no limit comparison catches (5e-324 s passed).
  if (!(move.duration() >= 1e-3) || !std::isfinite(move.duration())) {
    verdict_.fault = MoveFault::kBadRequest;
    verdict_.request_problem = "duration must be a finite number of seconds, at least 0.001 s";
    done_ = true;
    return;
  }
  // A sine-ramp whose t_a underflows to nothing (5e-324 of 0.4 s) jumps to its cruise speed:
  // no instant sees its acceleration, which no sample can show and no drive can give.
  if (!(move.profile().peakAccelerationInstants()[0] > 0.0)) {
    verdict_.fault = MoveFault::kBadRequest;
    verdict_.request_problem = "the acceleration phase is too short to have a single instant";
    done_ = true;
    return;
  }
  const double wanted = std::ceil(move.duration() / options_.sample_period);
  instants_ = CheckInstants(
      move.profile(), static_cast<int>(std::clamp(wanted, static_cast<double>(options_.min_samples),
                                                  static_cast<double>(options_.max_samples))));
  // The ends first: a bad goal is reported as such, not as whatever limit the path meets on
  // its way there.
  const archi::ArchiWorkspace workspace(dynamics_->kinematics().model());
  for (const double t : {0.0, move.duration()}) {
    verdict_.pose_verdict = workspace.check(move.at(t).pose, options_.stroke_margin);
    if (!verdict_.pose_verdict.ok()) {
      verdict_.fault = MoveFault::kPose;
      verdict_.time = t;
      done_ = true;
      return;
    }
  }
}

void MoveChecker::start(const CartesianExcitation& excitation,
                        const distribution::ForceDistribution& distribution) {
  excitation_ = excitation;
  excitation_mode_ = true;
  distribution_ = &distribution;
  verdict_ = MoveVerdict{};
  done_ = true;
  if (!excitation.start.allFinite()) {
    verdict_.fault = MoveFault::kBadRequest;
    verdict_.request_problem = "the start pose has a NaN or infinite coordinate";
    return;
  }
  if (const char* problem =
          seriesProblem(excitation.a, excitation.b, excitation.period, excitation.periods)) {
    verdict_.fault = MoveFault::kBadRequest;
    verdict_.request_problem = problem;
    return;
  }
  verdict_.pose_verdict = workspace_.check(excitation.start, options_.stroke_margin);
  if (!verdict_.pose_verdict.ok()) {
    verdict_.fault = MoveFault::kPose;
    return;
  }
  const double wanted = std::ceil(excitation.period / options_.sample_period);
  instants_ =
      CheckInstants(excitation.period,
                    static_cast<int>(std::clamp(wanted, static_cast<double>(options_.min_samples),
                                                static_cast<double>(options_.max_samples))));
  done_ = false;
}

bool MoveChecker::advance(int samples) {
  for (int n = 0; n < samples && !done_; ++n) {
    double t = 0.0;
    if (!instants_.next(t)) {
      verdict_ = MoveVerdict{};
      done_ = true;
      break;
    }
    if (!checkSample(t)) done_ = true;
  }
  return done_;
}

bool MoveChecker::checkSample(double t) {
  const archi::ArchiModel& model = dynamics_->kinematics().model();
  MoveVerdict& v = verdict_;
  const CartesianSetpoint sp = pathAt(t);
  v.time = t;
  // One sincos of θ for the pose check, the Jacobians and the velocity products.
  const double c = std::cos(sp.pose.z()), s = std::sin(sp.pose.z());
  v.pose_verdict = workspace_.check(sp.pose, options_.stroke_margin, c, s);
  if (!v.pose_verdict.ok()) {
    v.fault = MoveFault::kPose;
    return false;
  }
  const archi::JacobianParts parts = dynamics_->kinematics().jacobianParts(sp.pose, c, s);
  const archi::DriveVector speed = parts.jm * sp.velocity;
  const archi::Wrench wrench =
      dynamics_->inverseDynamics(parts.jm, sp.pose, sp.velocity, sp.acceleration, c, s);
  // Only the map the checked strategy uses.
  const distribution::DriveStatics statics = distribution::archiStatics(
      parts, distribution_->strategy() == distribution::Strategy::kTwoArmLike
                 ? distribution::kTwoArmMap
                 : distribution::kMinNormMap);
  distribution::DistributionResult forces;
  distribution_->distribute(statics, wrench, forces);
  for (int i = 0; i < 4; ++i) {
    const archi::DriveLimits& limits = model.drives[static_cast<std::size_t>(i)];
    // Friction comes on top of the inertial force, in the direction of motion.
    // Raised by what a peak can rise between two samples (CheckInstants), so none passes.
    const double need = kBetweenSamplesAllowance *
                        (std::abs(forces.forces[i]) + model.viscous_friction * std::abs(speed[i]) +
                         model.coulomb_friction);
    // Not-within rather than beyond: an acceleration that overflowed makes NaNs, which are
    // beyond no limit.
    if (!(std::abs(speed[i]) <= options_.speed_margin * limits.max_speed)) {
      v.fault = MoveFault::kDriveSpeed;
      v.drive = i;
      v.value = std::abs(speed[i]);
      v.limit = options_.speed_margin * limits.max_speed;
      return false;
    }
    if (!(need <= options_.force_margin * limits.max_force)) {
      v.fault = MoveFault::kDriveForce;
      v.drive = i;
      v.value = need;
      v.limit = options_.force_margin * limits.max_force;
      return false;
    }
  }
  return true;
}

MoveVerdict checkExcitation(const CartesianExcitation& excitation,
                            const archi::ArchiDynamics& dynamics,
                            const distribution::ForceDistribution& distribution,
                            const MoveCheckOptions& options) {
  MoveChecker checker(dynamics, options);
  checker.start(excitation, distribution);
  while (!checker.advance(1 << 20)) {
  }
  return checker.verdict();
}

MoveVerdict checkMove(const CartesianMove& move, const archi::ArchiDynamics& dynamics,
                      const distribution::ForceDistribution& distribution,
                      const MoveCheckOptions& options) {
  MoveChecker checker(dynamics, options);
  checker.start(move, distribution);
  while (!checker.advance(1 << 20)) {
  }
  return checker.verdict();
}

}  // namespace nacelle::trajectory
