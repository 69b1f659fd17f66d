// SPDX-License-Identifier: GPL-3.0-or-later
#include "robots/archi/archi_workspace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "units/angles.hpp"

namespace nacelle::archi {

double ArchiWorkspace::armAngle(double joint_y, double arm_length) {
  return std::asin(std::min(1.0, std::abs(joint_y) / arm_length));
}

PoseVerdict ArchiWorkspace::check(const Pose& pose, double stroke_margin) const {
  return check(pose, stroke_margin, std::cos(pose[2]), std::sin(pose[2]));
}

PoseVerdict ArchiWorkspace::check(const Pose& pose, double stroke_margin, double c,
                                  double s) const {
  const ArchiModel& m = kinematics_.model();
  if (!pose.allFinite()) return {PoseFault::kNotFinite, -1, 0.0, 0.0};
  // The soft limits of θ lie as far inside its range as the joint points' arc of the strokes'
  // margin: the supervisor (no margin) trips only past the range itself.
  const double theta_margin = m.nacelle_half_width > 0 ? stroke_margin / m.nacelle_half_width : 0;
  const double theta_low = m.min_theta + theta_margin, theta_high = m.max_theta - theta_margin;
  if (pose[2] < theta_low) return {PoseFault::kThetaRange, -1, pose[2], theta_low};
  if (pose[2] > theta_high) return {PoseFault::kThetaRange, -1, pose[2], theta_high};

  // jointPoints(pose), from the given trigonometry.
  const double d = m.nacelle_half_width;
  const double joint_y[2] = {pose.y() - d * s, pose.y() + d * s};
  for (int pair = 0; pair < 2; ++pair)
    if (std::abs(joint_y[pair]) >= m.arm_length)
      return {PoseFault::kUnreachable, pair, joint_y[pair], m.arm_length};
  for (int pair = 0; pair < 2; ++pair)
    if (joint_y[pair] * m.working_side <= 0.0)
      return {PoseFault::kWrongSide, pair, joint_y[pair], 0.0};
  for (int pair = 0; pair < 2; ++pair) {
    const double ratio = std::abs(joint_y[pair]) / m.arm_length;  // below 1: reachable
    if (ratio < sin_min_arm_angle_)
      return {PoseFault::kNearFlatArm, pair, armAngle(joint_y[pair], m.arm_length),
              m.min_arm_angle};
    if (ratio > sin_max_arm_angle_)
      return {PoseFault::kNearVerticalArm, pair, armAngle(joint_y[pair], m.arm_length),
              m.max_arm_angle};
  }
  DriveVector q;
  DriveJacobian jm;
  kinematics_.inverse(pose, c, s, q, jm);
  for (int i = 0; i < kDriveCount; ++i) {
    const DriveLimits& drive = m.drives[static_cast<std::size_t>(i)];
    const double low = drive.stroke_min + stroke_margin, high = drive.stroke_max - stroke_margin;
    if (q[i] < low) return {PoseFault::kOutOfStroke, i, q[i], low};
    if (q[i] > high) return {PoseFault::kOutOfStroke, i, q[i], high};
  }
  return {};
}

double ArchiWorkspace::softLimitExcess(const Pose& pose, double stroke_margin) const {
  const ArchiModel& m = kinematics_.model();
  const PoseVerdict v = check(pose, stroke_margin);
  if (v.ok()) return 0.0;
  if (v.fault == PoseFault::kNotFinite || v.fault == PoseFault::kUnreachable ||
      v.fault == PoseFault::kWrongSide)
    return std::numeric_limits<double>::infinity();
  // θ beyond its range counts as the arc the joint points travel past it (m).
  double excess = std::max({0.0, m.nacelle_half_width * (m.min_theta - pose[2]) + stroke_margin,
                            m.nacelle_half_width * (pose[2] - m.max_theta) + stroke_margin});
  const JointPoints b = kinematics_.jointPoints(pose);
  for (const double y : {b.b12.y(), b.b34.y()}) {
    const double angle = armAngle(y, m.arm_length);
    excess = std::max({excess, m.arm_length * (m.min_arm_angle - angle),
                       m.arm_length * (angle - m.max_arm_angle)});
  }
  DriveVector q;
  kinematics_.inverse(pose, q);
  for (int i = 0; i < kDriveCount; ++i) {
    const DriveLimits& drive = m.drives[static_cast<std::size_t>(i)];
    excess = std::max({excess, drive.stroke_min + stroke_margin - q[i],
                       q[i] - (drive.stroke_max - stroke_margin)});
  }
  return excess;
}

std::string describe(const PoseVerdict& v) {
  char line[200];
  describe(v, line, sizeof line);
  return line;
}

void describe(const PoseVerdict& v, char* line, std::size_t size) {
  const char* pair = v.index == 0 ? "B12 (drives 1, 2)" : "B34 (drives 3, 4)";
  switch (v.fault) {
    case PoseFault::kNone:
      std::snprintf(line, size, "pose is valid");
      break;
    case PoseFault::kNotFinite:
      std::snprintf(line, size, "pose has a NaN or infinite coordinate");
      break;
    case PoseFault::kThetaRange:
      std::snprintf(line, size, "theta %.4f rad (%.1f deg) is outside its range (limit %.4f rad)",
                    v.value, units::degrees(v.value), v.limit);
      break;
    case PoseFault::kUnreachable:
      std::snprintf(line, size, "unreachable: joint %s at y = %.4f m, arms reach |y| < %.4f m",
                    pair, v.value, v.limit);
      break;
    case PoseFault::kWrongSide:
      std::snprintf(line, size,
                    "joint %s at y = %.4f m is on the wrong side of the rails (works at y %s 0)",
                    pair, v.value, v.value > 0 ? "<" : ">");
      break;
    case PoseFault::kNearFlatArm:
      std::snprintf(line, size,
                    "too close to a pair singularity: arms of %s at %.2f deg from the rail, "
                    "minimum %.2f deg",
                    pair, units::degrees(v.value), units::degrees(v.limit));
      break;
    case PoseFault::kNearVerticalArm:
      std::snprintf(line, size,
                    "too close to a pair singularity: arms of %s at %.2f deg from the rail, "
                    "maximum %.2f deg",
                    pair, units::degrees(v.value), units::degrees(v.limit));
      break;
    case PoseFault::kOutOfStroke:
      // Which end: below the limit is the stroke's start, above it its end.
      std::snprintf(line, size, "drive %d at %.4f m leaves its stroke (%s %.4f m)", v.index + 1,
                    v.value, v.value < v.limit ? "start" : "end", v.limit);
      break;
  }
}

}  // namespace nacelle::archi
