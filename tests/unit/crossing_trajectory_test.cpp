// SPDX-License-Identifier: GPL-3.0-or-later
// DexTAR's crossing trajectory: rest to rest, through the singular point at 0.3 s and 0.5 s
// with zero acceleration and jerk and a non-zero speed, monotonic, clear of Type 1.
#include <gtest/gtest.h>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"
#include "trajectory/crossing_trajectory.hpp"

namespace nacelle::trajectory {
namespace {

Eigen::Vector2d singularPoint() {
  const five_bar::FiveBarModel m = config::loadFiveBarModel(config::defaultRobotConfig("dextar"));
  const double l = m.link_length, a = m.base;
  return {0.0, std::sqrt(l * l - (l - a / 2) * (l - a / 2))};
}

TEST(CrossingTrajectory, PapersScenarioMeetsEveryCondition) {
  const Eigen::Vector2d ps = singularPoint();
  const CrossingTrajectory path = CrossingTrajectory::paper(ps);
  EXPECT_TRUE(path.monotonic());
  // Rest at both ends and at Pf.
  for (const double t : {0.0, 0.8}) {
    EXPECT_LT((path.at(t).position - Eigen::Vector2d(0.0, 0.15)).norm(), 1e-12);
    EXPECT_LT(path.at(t).velocity.norm(), 1e-12);
  }
  EXPECT_LT((path.at(0.4).position - Eigen::Vector2d(0.0, 0.02)).norm(), 1e-9);
  EXPECT_LT(path.at(0.4).velocity.norm(), 1e-9);
  // Through Ps at both crossings, with no acceleration or jerk and some speed.
  for (const double t : {0.3, 0.5}) {
    const PathPoint p = path.at(t);
    EXPECT_LT((p.position - ps).norm(), 1e-9) << t;
    EXPECT_LT(p.acceleration.norm(), 1e-7) << t;
    EXPECT_LT(p.jerk.norm(), 1e-5) << t;
    EXPECT_GT(p.velocity.norm(), 0.05) << t;
  }
  EXPECT_LT(path.at(0.3).velocity.y(), 0.0);  // going down
  EXPECT_GT(path.at(0.5).velocity.y(), 0.0);  // coming back
}

TEST(CrossingTrajectory, DerivativesAreConsistent) {
  const CrossingTrajectory path = CrossingTrajectory::paper(singularPoint());
  const double h = 1e-6;
  // Away from t = 0.4, the turn-round at Pf: at rest there, the jerk flips sign (acceleration
  // stays continuous), which a central difference of the velocity sees as an O(h·jerk) error.
  for (double t = 0.011; t < 0.79; t += 0.013) {
    if (std::abs(t - 0.4) < 1e-3) continue;
    const PathPoint a = path.at(t - h), b = path.at(t), c = path.at(t + h);
    EXPECT_LT(((c.position - a.position) / (2 * h) - b.velocity).norm(), 1e-6) << t;
    EXPECT_LT(((c.velocity - a.velocity) / (2 * h) - b.acceleration).norm(),
              1e-5 * (1.0 + b.acceleration.norm()))
        << t;
  }
}

TEST(CrossingTrajectory, StaysClearOfType1AndReachable) {
  const five_bar::FiveBarKinematics k(
      config::loadFiveBarModel(config::defaultRobotConfig("dextar")));
  const CrossingTrajectory path = CrossingTrajectory::paper(singularPoint());
  double closest_type1 = 1.0;
  for (double t = 0.0; t <= 0.8; t += 1e-3) {
    five_bar::Joints q;
    ASSERT_TRUE(k.inverse(path.at(t).position, q)) << t;
    closest_type1 = std::min(closest_type1, k.type1Measure(path.at(t).position, q));
  }
  EXPECT_GT(closest_type1, 0.1);
}

}  // namespace
}  // namespace nacelle::trajectory
