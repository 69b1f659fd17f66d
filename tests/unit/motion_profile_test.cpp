// SPDX-License-Identifier: GPL-3.0-or-later
// Timing laws: boundary values, derivatives consistent with each other, the sine/ramp's peaks.
#include <gtest/gtest.h>

#include "trajectory/cartesian_move.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::trajectory {
namespace {

TEST(MotionProfile, EveryKindIsRestToRestAndItsDerivativesAgree) {
  for (const ProfileKind kind :
       {ProfileKind::kSineRamp, ProfileKind::kCycloidal, ProfileKind::kQuintic}) {
    const MotionProfile p(kind, 0.4, 0.25);
    EXPECT_EQ(p.at(0.0).s, 0.0);
    EXPECT_EQ(p.at(0.4).s, 1.0);
    EXPECT_EQ(p.at(-1.0).s_dot, 0.0);
    EXPECT_EQ(p.at(5.0).s, 1.0);
    const double h = 1e-6;
    double previous_s = 0.0;
    for (double t = 0.001; t < 0.399; t += 0.0037) {
      const ProfilePoint a = p.at(t - h), b = p.at(t), c = p.at(t + h);
      EXPECT_NEAR((c.s - a.s) / (2 * h), b.s_dot, 1e-6) << profileName(kind) << " t=" << t;
      EXPECT_NEAR((c.s_dot - a.s_dot) / (2 * h), b.s_ddot, 1e-3) << profileName(kind) << " t=" << t;
      EXPECT_GE(b.s, previous_s);  // monotonic
      previous_s = b.s;
    }
  }
}

TEST(MotionProfile, SineRampPeaksAsDerived) {
  // Thirds: cruise speed 1.5/T, peak acceleration V·π/(2 t_a).
  const double T = 0.4;
  const MotionProfile p(ProfileKind::kSineRamp, T);
  EXPECT_NEAR(p.at(T / 2).s_dot, 1.5 / T, 1e-12);
  EXPECT_NEAR(p.at(T / 6).s_ddot, (1.5 / T) * std::numbers::pi / (2 * T / 3), 1e-9);
  EXPECT_EQ(p.at(T / 2).s_ddot, 0.0);
  EXPECT_NEAR(p.at(T / 2).s, 0.5, 1e-12);
}

TEST(MotionProfile, QuinticPeaksAtItsNamedMultipleOfTheMeanSpeed) {
  const double T = 0.4;
  const MotionProfile p(ProfileKind::kQuintic, T);
  EXPECT_NEAR(p.at(T / 2).s_dot, kQuinticPeakToMeanSpeed / T, 1e-12);
  for (double t = 0.0; t <= T; t += T / 64)
    EXPECT_LE(p.at(t).s_dot, kQuinticPeakToMeanSpeed / T + 1e-12) << "t=" << t;
}

TEST(MotionProfile, SineRampBreakpointsAreItsPhaseBoundariesAndAccelerationPeaks) {
  const MotionProfile quarters(ProfileKind::kSineRamp, 0.4, 0.25);
  const ProfileBreakpoints b = quarters.breakpoints();
  ASSERT_EQ(b.count, 6);
  const double expected[] = {0.0, 0.05, 0.1, 0.3, 0.35, 0.4};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b.t[static_cast<std::size_t>(i)], expected[i], 1e-15);
  EXPECT_NEAR(quarters.peakAccelerationInstants()[0], 0.05, 1e-15);
  EXPECT_NEAR(quarters.peakAccelerationInstants()[1], 0.35, 1e-15);
  // Halves: no cruise, so t_a and T − t_a are one breakpoint.
  EXPECT_EQ(MotionProfile(ProfileKind::kSineRamp, 0.4, 0.5).breakpoints().count, 5);
  // A phase a millionth of the move long is still there.
  const ProfileBreakpoints tiny = MotionProfile(ProfileKind::kSineRamp, 0.4, 1e-6).breakpoints();
  ASSERT_EQ(tiny.count, 6);
  EXPECT_DOUBLE_EQ(tiny.t[2], 0.4e-6);
}

TEST(MotionProfile, PeakAccelerationInstantsAreWhereEveryKindPeaks) {
  for (const ProfileKind kind :
       {ProfileKind::kSineRamp, ProfileKind::kCycloidal, ProfileKind::kQuintic}) {
    const MotionProfile p(kind, 0.4, 0.1);
    const std::array<double, 2> peak = p.peakAccelerationInstants();
    const double accelerating = p.at(peak[0]).s_ddot, braking = p.at(peak[1]).s_ddot;
    EXPECT_GT(accelerating, 0.0) << profileName(kind);
    EXPECT_LT(braking, 0.0) << profileName(kind);
    for (int n = 0; n <= 100000; ++n) {
      const double a = p.at(0.4 * n / 100000).s_ddot;
      EXPECT_LE(a, accelerating * (1 + 1e-12)) << profileName(kind) << " n=" << n;
      EXPECT_GE(a, braking * (1 + 1e-12)) << profileName(kind) << " n=" << n;
    }
  }
}

TEST(MotionProfile, BetweenTwoBreakpointsSpeedAndAccelerationAreMonotone) {
  // So a profile's extremes are at its breakpoints, and a check that samples each piece sees
  // every phase.
  for (const ProfileKind kind :
       {ProfileKind::kSineRamp, ProfileKind::kCycloidal, ProfileKind::kQuintic}) {
    const MotionProfile p(kind, 0.4, 0.2);
    const ProfileBreakpoints b = p.breakpoints();
    for (int piece = 0; piece + 1 < b.count; ++piece) {
      const double begin = b.t[static_cast<std::size_t>(piece)];
      const double end = b.t[static_cast<std::size_t>(piece + 1)];
      bool speed_rises = false, speed_falls = false, accel_rises = false, accel_falls = false;
      ProfilePoint previous = p.at(begin);
      for (int n = 1; n <= 1000; ++n) {
        const ProfilePoint now = p.at(begin + (end - begin) * n / 1000);
        speed_rises |= now.s_dot > previous.s_dot + 1e-9;
        speed_falls |= now.s_dot < previous.s_dot - 1e-9;
        accel_rises |= now.s_ddot > previous.s_ddot + 1e-7;
        accel_falls |= now.s_ddot < previous.s_ddot - 1e-7;
        previous = now;
      }
      EXPECT_FALSE(speed_rises && speed_falls) << profileName(kind) << " piece " << piece;
      EXPECT_FALSE(accel_rises && accel_falls) << profileName(kind) << " piece " << piece;
    }
  }
}

TEST(MotionProfile, ParsesItsNames) {
  EXPECT_EQ(parseProfile("sine-ramp"), ProfileKind::kSineRamp);
  EXPECT_EQ(parseProfile("quintic"), ProfileKind::kQuintic);
  EXPECT_FALSE(parseProfile("trapezoid").has_value());
}

TEST(CartesianMove, PaperMoveReachesTheReportedSpeedAndAcceleration) {
  // DESIGN: the paper's move with thirds peaks near 1.6 m/s and 1.9 g.
  const CartesianMove move(planar::Pose(0.95, -0.5, std::numbers::pi / 2),
                           planar::Pose(1.35, -0.65, 0.0),
                           MotionProfile(ProfileKind::kSineRamp, 0.4));
  double speed = 0.0, accel = 0.0;
  for (double t = 0.0; t <= 0.4; t += 1e-4) {
    const CartesianSetpoint sp = move.at(t);
    speed = std::max(speed, sp.velocity.head<2>().norm());
    accel = std::max(accel, sp.acceleration.head<2>().norm());
  }
  EXPECT_NEAR(speed, 1.60, 0.01);
  EXPECT_NEAR(accel / 9.80665, 1.92, 0.02);
}

TEST(JogGenerator, RampsToTheTargetAndBackToRest) {
  JogGenerator jog(planar::Pose(2.0, 2.0, 10.0));
  jog.start(planar::Pose(1.0, -0.5, 0.0));
  jog.setTargetVelocity(planar::Pose(0.1, 0.0, 0.0));
  CartesianSetpoint sp;
  for (int n = 0; n < 200; ++n) sp = jog.step(5e-4);  // 0.1 s: ramped in 0.05 s
  EXPECT_DOUBLE_EQ(sp.velocity.x(), 0.1);
  EXPECT_GT(sp.pose.x(), 1.0);
  jog.setTargetVelocity(planar::Pose::Zero());
  for (int n = 0; n < 200; ++n) sp = jog.step(5e-4);
  EXPECT_EQ(sp.velocity.x(), 0.0);
  EXPECT_TRUE(jog.atRest());
  EXPECT_LE(std::abs(sp.acceleration.x()), 2.0 + 1e-9);
}

}  // namespace
}  // namespace nacelle::trajectory
