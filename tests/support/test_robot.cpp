// SPDX-License-Identifier: GPL-3.0-or-later
#include "support/test_robot.hpp"

#include <cmath>
#include <numbers>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "robots/archi/archi_workspace.hpp"

namespace nacelle::testing {

const archi::ArchiModel& archiModel() {
  static const archi::ArchiModel model =
      config::loadArchiModel(config::defaultRobotConfig("archi"));
  return model;
}

archi::Pose RandomArchiPoses::next() {
  const archi::ArchiWorkspace workspace(archiModel());
  std::uniform_real_distribution<double> x(0.0, 2.2), y(-0.9, 0.0),
      theta(-2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  while (true) {
    const archi::Pose pose(x(rng_), y(rng_), theta(rng_));
    if (workspace.check(pose).ok()) return pose;
  }
}

archi::Pose RandomArchiPoses::nextNearMargin(double margin) {
  const archi::ArchiModel& m = archiModel();
  while (true) {
    const archi::Pose pose = next();
    const double d = m.nacelle_half_width;
    const double y12 = pose.y() - d * std::sin(pose.z());
    const double y34 = pose.y() + d * std::sin(pose.z());
    for (const double y : {y12, y34}) {
      const double angle = archi::ArchiWorkspace::armAngle(y, m.arm_length);
      if (angle - m.min_arm_angle < margin || m.max_arm_angle - angle < margin) return pose;
    }
  }
}

archi::Wrench RandomArchiPoses::nextWrench(double force_scale, double moment_scale) {
  std::normal_distribution<double> unit(0.0, 1.0);
  return {force_scale * unit(rng_), force_scale * unit(rng_), moment_scale * unit(rng_)};
}

}  // namespace nacelle::testing
