// SPDX-License-Identifier: GPL-3.0-or-later
// DexTAR five-bar kinematics: round trips in both assembly modes, J_inv against finite
// differences, the Type 2 singular point of the paper, and the assembly mode as the sign of δ.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include <Eigen/LU>

#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::five_bar {
namespace {

const FiveBarModel& dextar() {
  static const FiveBarModel m = config::loadFiveBarModel(config::defaultRobotConfig("dextar"));
  return m;
}

/// Random end-effector points the legs reach, away from Type 1 and Type 2 singularities.
std::vector<Point> workspacePoints(unsigned seed, int count) {
  const FiveBarKinematics k(dextar());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-0.12, 0.12), y(-0.15, 0.17);
  std::vector<Point> out;
  while (static_cast<int>(out.size()) < count) {
    const Point c(x(rng), y(rng));
    Joints q;
    if (!k.inverse(c, q)) continue;
    if (std::abs(k.delta(c, q)) < 0.05 || k.type1Measure(c, q) < 0.05) continue;
    out.push_back(c);
  }
  return out;
}

TEST(FiveBarKinematics, LoadsThePapersGeometry) {
  EXPECT_DOUBLE_EQ(dextar().base, 0.118);
  EXPECT_DOUBLE_EQ(dextar().link_length, 0.09);
}

TEST(FiveBarKinematics, InverseThenForwardInTheSameAssemblyModeRoundTrips) {
  const FiveBarKinematics k(dextar());
  for (const Point& c : workspacePoints(1, 2000)) {
    Joints q;
    ASSERT_TRUE(k.inverse(c, q));
    const Elbows e = k.elbows(q);
    EXPECT_NEAR((c - e.b).norm(), dextar().link_length, 1e-12);
    EXPECT_NEAR((c - e.d).norm(), dextar().link_length, 1e-12);
    const int mode = k.delta(c, q) > 0 ? 1 : -1;
    Point back;
    ASSERT_TRUE(k.forward(q, mode, back));
    EXPECT_LT((back - c).norm(), 1e-12);
    // The other assembly mode is another point for the same joints.
    Point other;
    ASSERT_TRUE(k.forward(q, -mode, other));
    EXPECT_GT((other - c).norm(), 1e-4);
    EXPECT_LT(k.delta(other, q) * mode, 0.0);
  }
}

TEST(FiveBarKinematics, RoundTripsInEveryWorkingAndAssemblyMode) {
  // All four working modes (each elbow on either side), both assembly modes each.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-0.12, 0.12), y(-0.17, 0.17);
  for (int m1 : {1, -1})
    for (int m2 : {1, -1}) {
      FiveBarModel model = dextar();
      model.working_mode[0] = m1;
      model.working_mode[1] = m2;
      const FiveBarKinematics k(model);
      int checked = 0, per_mode[2] = {0, 0};
      while (checked < 500) {
        const Point c(x(rng), y(rng));
        Joints q;
        if (!k.inverse(c, q)) continue;
        if (std::abs(k.delta(c, q)) < 0.05 || k.type1Measure(c, q) < 0.05) continue;
        ++checked;
        // Each elbow on the side of motor → C its working mode names.
        const Elbows e = k.elbows(q);
        const auto side = [](const Point& m, const Point& to, const Point& elbow) {
          const Point u = to - m, v = elbow - m;
          return u.x() * v.y() - u.y() * v.x() > 0 ? 1 : -1;
        };
        EXPECT_EQ(side(k.motorA(), c, e.b), m1);
        EXPECT_EQ(side(k.motorE(), c, e.d), m2);
        const int mode = k.delta(c, q) > 0 ? 1 : -1;
        ++per_mode[mode > 0 ? 0 : 1];
        Point back, nearest;
        int tracked = 0;
        ASSERT_TRUE(k.forward(q, mode, back));
        EXPECT_LT((back - c).norm(), 1e-12) << "modes " << m1 << m2;
        ASSERT_TRUE(k.forwardNearest(q, c + Point(1e-4, -1e-4), nearest, tracked));
        EXPECT_EQ(tracked, mode);
        EXPECT_LT((nearest - c).norm(), 1e-12);
      }
      EXPECT_GT(per_mode[0], 20) << "modes " << m1 << m2 << ": assembly mode +1 sampled";
      EXPECT_GT(per_mode[1], 20) << "modes " << m1 << m2 << ": assembly mode -1 sampled";
    }
}

TEST(FiveBarKinematics, InverseJacobianMatchesFiniteDifferences) {
  const FiveBarKinematics k(dextar());
  const double h = 1e-7;
  for (const Point& c : workspacePoints(2, 1000)) {
    Joints q;
    ASSERT_TRUE(k.inverse(c, q));
    const Jacobians j = k.jacobians(c, q);
    for (int axis = 0; axis < 2; ++axis) {
      Joints plus, minus;
      ASSERT_TRUE(k.inverse(c + h * Point::Unit(axis), plus));
      ASSERT_TRUE(k.inverse(c - h * Point::Unit(axis), minus));
      const Joints numeric = (plus - minus) / (2 * h);
      EXPECT_LT((j.j_inv.col(axis) - numeric).norm(), 1e-5 * (1.0 + numeric.norm()))
          << c.transpose();
    }
  }
}

TEST(FiveBarKinematics, Type2SingularityOnTheAxisIsThePapersPoint) {
  // CB and CD aligned with C on x = 0: B, C, D on one horizontal line, |BC| = l, so
  // y² = l² − (l − a/2)²: 0.08449 m, q1 = 110.15° (DESIGN.md; the paper's Ps = (0, 0.084)).
  const FiveBarKinematics k(dextar());
  const double l = dextar().link_length, a = dextar().base;
  const double y_s = std::sqrt(l * l - (l - a / 2) * (l - a / 2));
  EXPECT_NEAR(y_s, 0.08449, 1e-5);
  const Point singular(0.0, y_s);
  Joints q;
  ASSERT_TRUE(k.inverse(singular, q));
  EXPECT_NEAR(q[0] * 180.0 / std::numbers::pi, 110.15, 0.01);
  EXPECT_NEAR(k.delta(singular, q), 0.0, 1e-9);
  EXPECT_NEAR(k.jacobians(singular, q).a.determinant(), 0.0, 1e-12);
  // δ changes sign along the paper's path through it: P0 = (0, 0.15) and Pf = (0, 0.02).
  Joints q0, qf;
  ASSERT_TRUE(k.inverse(Point(0.0, 0.15), q0));
  ASSERT_TRUE(k.inverse(Point(0.0, 0.02), qf));
  EXPECT_LT(k.delta(Point(0.0, 0.15), q0) * k.delta(Point(0.0, 0.02), qf), 0.0);
  EXPECT_GT(k.type1Measure(Point(0.0, 0.15), q0), 0.1);
  EXPECT_GT(k.type1Measure(Point(0.0, 0.02), qf), 0.1);
}

TEST(FiveBarKinematics, RefusesWhatTheLegsCannotReach) {
  const FiveBarKinematics k(dextar());
  Joints q = Joints::Constant(3.0);
  EXPECT_FALSE(k.inverse(Point(0.0, 0.3), q));
  EXPECT_FALSE(k.inverse(Point(std::nan(""), 0.1), q));
  EXPECT_EQ(q, Joints::Constant(3.0));
  Point c;
  EXPECT_FALSE(k.forward(Joints(std::numbers::pi, 0.0), 1, c));  // elbows 0.298 m apart > 2l
}

TEST(FiveBarKinematics, ElbowsAStretchedLoopApartGiveTheSingularPointWithinTheTolerance) {
  // A loop stretched under tension reads elbows a little more than 2l apart: the estimate is
  // then the singular point between them, on the reference's side; far beyond, no estimate.
  const FiveBarKinematics k(dextar());
  const Point singular = k.axisSingularPoint();
  Joints q;
  ASSERT_TRUE(k.inverse(singular, q));
  const double spread = 2e-4;  // rad: the elbows ~17 µm further apart each
  const Joints stretched(q[0] + spread, q[1] - spread);
  const Elbows e = k.elbows(stretched);
  const double beyond = (e.d - e.b).norm() / (2.0 * dextar().link_length) - 1.0;
  ASSERT_GT(beyond, 0.0);
  ASSERT_LT(beyond, 0.01);
  Point c;
  int mode = 0;
  EXPECT_FALSE(k.forwardNearest(stretched, singular, c, mode));  // no tolerance: no solution
  ASSERT_TRUE(k.forwardNearest(stretched, singular + Point(0.0, -1e-3), c, mode, 0.01));
  EXPECT_LT((c - 0.5 * (e.b + e.d)).norm(), 1e-12);
  EXPECT_EQ(mode, -1);
  ASSERT_TRUE(k.forwardNearest(stretched, singular + Point(0.0, 1e-3), c, mode, 0.01));
  EXPECT_EQ(mode, 1);
  EXPECT_FALSE(k.forwardNearest(stretched, singular, c, mode, beyond / 2.0));
}

TEST(FiveBarKinematics, ConfigErrorsNameTheKey) {
  try {
    config::loadFiveBarModel(config::defaultRobotConfig("archi"));
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot: expected 'dextar', got 'archi'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nacelle::five_bar
