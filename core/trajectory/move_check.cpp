#include "trajectory/move_check.hpp"

#include <cmath>
#include <cstdio>

namespace nacelle::trajectory {

std::string describe(const MoveVerdict& v) {
  char line[256];
  switch (v.fault) {
    case MoveFault::kNone:
      return "move is within every limit";
    case MoveFault::kBadRequest:
      return std::string("bad move: ") + v.request_problem;
    case MoveFault::kPose:
      std::snprintf(line, sizeof line, "at t = %.4f s: %s", v.time,
                    archi::describe(v.pose_verdict).c_str());
      break;
    case MoveFault::kDriveSpeed:
      std::snprintf(line, sizeof line, "at t = %.4f s drive %d needs %.3f m/s, limit %.3f m/s",
                    v.time, v.drive + 1, v.value, v.limit);
      break;
    case MoveFault::kDriveForce:
      std::snprintf(line, sizeof line, "at t = %.4f s drive %d needs %.1f N, limit %.1f N", v.time,
                    v.drive + 1, v.value, v.limit);
      break;
  }
  return line;
}

MoveVerdict checkMove(const CartesianMove& move, const archi::ArchiDynamics& dynamics,
                      const distribution::ForceDistribution& distribution,
                      const MoveCheckOptions& options) {
  MoveVerdict v;
  if (!move.from().allFinite() || !move.to().allFinite()) {
    v.fault = MoveFault::kBadRequest;
    v.request_problem = "a pose has a NaN or infinite coordinate";
    return v;
  }
  if (!(move.duration() > 0.0) || !std::isfinite(move.duration())) {
    v.fault = MoveFault::kBadRequest;
    v.request_problem = "duration must be a positive finite number of seconds";
    return v;
  }
  const archi::ArchiModel& model = dynamics.kinematics().model();
  const archi::ArchiWorkspace workspace(model);
  // The ends first: a bad goal is reported as such, not as whatever limit the path meets on
  // its way there.
  for (const double t : {0.0, move.duration()}) {
    v.pose_verdict = workspace.check(move.at(t).pose);
    if (!v.pose_verdict.ok()) {
      v.fault = MoveFault::kPose;
      v.time = t;
      return v;
    }
  }
  const int samples = static_cast<int>(std::ceil(move.duration() / options.sample_period));
  distribution::DistributionResult forces;
  for (int n = 0; n <= samples; ++n) {
    const double t = std::min(move.duration(), n * options.sample_period);
    const CartesianSetpoint sp = move.at(t);
    v.time = t;
    v.pose_verdict = workspace.check(sp.pose);
    if (!v.pose_verdict.ok()) {
      v.fault = MoveFault::kPose;
      return v;
    }
    const archi::DriveJacobian jm = dynamics.kinematics().jacobian(sp.pose);
    const archi::DriveVector speed = jm * sp.velocity;
    const archi::Wrench wrench = dynamics.inverseDynamics(sp.pose, sp.velocity, sp.acceleration);
    const distribution::DriveStatics statics =
        distribution::archiStatics(dynamics.kinematics().jacobianParts(sp.pose));
    distribution.distribute(statics, wrench, forces);
    for (int i = 0; i < 4; ++i) {
      const archi::DriveLimits& limits = model.drives[static_cast<std::size_t>(i)];
      // Friction comes on top of the inertial force, in the direction of motion.
      const double need = std::abs(forces.forces[i]) + model.viscous_friction * std::abs(speed[i]) +
                          model.coulomb_friction;
      if (std::abs(speed[i]) > options.speed_margin * limits.max_speed) {
        v.fault = MoveFault::kDriveSpeed;
        v.drive = i;
        v.value = std::abs(speed[i]);
        v.limit = options.speed_margin * limits.max_speed;
        return v;
      }
      if (need > options.force_margin * limits.max_force) {
        v.fault = MoveFault::kDriveForce;
        v.drive = i;
        v.value = need;
        v.limit = options.force_margin * limits.max_force;
        return v;
      }
    }
  }
  return {};
}

}  // namespace nacelle::trajectory
