// SPDX-License-Identifier: GPL-3.0-or-later
// Moves are checked along their whole path, and a refusal says when and which limit.
#include <gtest/gtest.h>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "support/test_robot.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle::trajectory {
namespace {

using archi::Pose;

MoveVerdict check(const Pose& from, const Pose& to, double duration) {
  const archi::ArchiDynamics dynamics(testing::archiModel());
  return checkMove(CartesianMove(from, to, MotionProfile(ProfileKind::kSineRamp, duration)),
                   dynamics, distribution::MinInfinityNorm());
}

const Pose kStart(0.95, -0.5, std::numbers::pi / 2), kGoal(1.35, -0.65, 0.0);

TEST(MoveCheck, PaperMoveIsWithinEveryLimit) {
  const MoveVerdict v = check(kStart, kGoal, 0.4);
  EXPECT_TRUE(v.ok()) << describe(v);
}

TEST(MoveCheck, TooFastRefusedForDriveSpeedWithTime) {
  const MoveVerdict v = check(kStart, kGoal, 0.3);
  ASSERT_EQ(v.fault, MoveFault::kDriveSpeed) << describe(v);
  EXPECT_GT(v.time, 0.0);
  EXPECT_LT(v.time, 0.3);
  EXPECT_GT(v.value, 2.5);
  EXPECT_NE(describe(v).find("m/s, limit 2.500 m/s"), std::string::npos) << describe(v);
}

TEST(MoveCheck, ShortHardMoveRefusedForDriveForce) {
  // 5 cm in 25 ms: slow drives, huge acceleration.
  const MoveVerdict v = check(Pose(1.1, -0.55, 0.0), Pose(1.15, -0.55, 0.0), 0.025);
  ASSERT_EQ(v.fault, MoveFault::kDriveForce) << describe(v);
  EXPECT_NE(describe(v).find("N, limit 675.0 N"), std::string::npos) << describe(v);
}

TEST(MoveCheck, BadGoalIsReportedAsTheGoal) {
  // The path would meet other limits on its way; the refusal names the goal's own fault.
  const MoveVerdict v = check(Pose(1.1, -0.55, 0.0), Pose(1.1, -0.15, 0.0), 2.0);
  ASSERT_EQ(v.fault, MoveFault::kPose) << describe(v);
  EXPECT_EQ(v.pose_verdict.fault, archi::PoseFault::kNearFlatArm);
  EXPECT_EQ(v.time, 2.0);
  EXPECT_NE(describe(v).find("at t = 2.0000 s"), std::string::npos) << describe(v);
}

TEST(MoveCheck, MarginCrossedOnlyMidwayIsRefused) {
  // Nearly half a turn with flattish arms: both ends are valid, but at θ = π/2 the joint B34 rises
  // d = 55 mm and its arms fall under the 10° margin.
  const Pose from(1.0, -0.2, 0.0), to(1.0, -0.2, 3.0);  // inside θ's range (±π)
  const archi::ArchiWorkspace workspace(testing::archiModel());
  ASSERT_TRUE(workspace.check(from).ok());
  ASSERT_TRUE(workspace.check(to).ok());
  const MoveVerdict v = check(from, to, 3.0);
  ASSERT_EQ(v.fault, MoveFault::kPose) << describe(v);
  EXPECT_EQ(v.pose_verdict.fault, archi::PoseFault::kNearFlatArm);
  EXPECT_GT(v.time, 0.3);
  EXPECT_LT(v.time, 1.5);
}

TEST(MoveCheck, BadRequestsRefused) {
  EXPECT_EQ(check(kStart, Pose(1.0, std::nan(""), 0.0), 1.0).fault, MoveFault::kBadRequest);
  EXPECT_EQ(check(kStart, kGoal, 0.0).fault, MoveFault::kBadRequest);
}

TEST(MoveCheck, TheStrategyThatWillRunTheMoveDecidesTheForceLimit) {
  // Min-inf needs less peak force than min-2 for the same motion, so shortening a move makes
  // min-2 refuse it first: there is a duration that min-inf accepts and min-2 refuses.
  const archi::ArchiDynamics dynamics(testing::archiModel());
  double separating = 0.0;
  for (double duration = 0.2; duration > 0.01 && separating == 0.0; duration *= 0.97) {
    const CartesianMove move(Pose(1.1, -0.55, 0.3), Pose(1.2, -0.6, -0.3),
                             MotionProfile(ProfileKind::kSineRamp, duration));
    MoveCheckOptions force_only;
    force_only.speed_margin = 100.0;  // look at forces alone
    const MoveVerdict two = checkMove(move, dynamics, distribution::MinEuclideanNorm(), force_only);
    const MoveVerdict inf = checkMove(move, dynamics, distribution::MinInfinityNorm(), force_only);
    if (two.fault == MoveFault::kDriveForce) {
      EXPECT_TRUE(inf.ok()) << describe(inf);
      separating = duration;
    }
  }
  EXPECT_GT(separating, 0.0);
}

}  // namespace
}  // namespace nacelle::trajectory
