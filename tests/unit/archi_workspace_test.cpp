// SPDX-License-Identifier: GPL-3.0-or-later
// Validity of ARCHI poses: every refusal has its reason.
#include <gtest/gtest.h>

#include <numbers>

#include "robots/archi/archi_workspace.hpp"
#include "support/test_robot.hpp"

namespace nacelle::archi {
namespace {

using testing::archiModel;

constexpr double kPi = std::numbers::pi;

TEST(ArchiWorkspace, PaperMoveEndsAreValid) {
  const ArchiWorkspace w(archiModel());
  EXPECT_TRUE(w.check(Pose(0.95, -0.5, kPi / 2)).ok())
      << describe(w.check(Pose(0.95, -0.5, kPi / 2)));
  EXPECT_TRUE(w.check(Pose(1.35, -0.65, 0.0)).ok()) << describe(w.check(Pose(1.35, -0.65, 0.0)));
}

TEST(ArchiWorkspace, EachFaultIsReportedWithItsReason) {
  const ArchiWorkspace w(archiModel());
  struct Case {
    Pose pose;
    PoseFault fault;
    const char* words;
  };
  const Case cases[] = {
      {Pose(1.0, std::nan(""), 0.0), PoseFault::kNotFinite, "NaN"},
      {Pose(1.0, -0.9, 0.0), PoseFault::kUnreachable, "unreachable"},
      {Pose(1.0, 0.3, 0.0), PoseFault::kWrongSide, "wrong side"},
      {Pose(1.0, -0.1, 0.0), PoseFault::kNearFlatArm, "pair singularity"},
      {Pose(1.0, -0.87, 0.0), PoseFault::kNearVerticalArm, "pair singularity"},
      {Pose(0.3, -0.5, 0.0), PoseFault::kOutOfStroke, "stroke"},
  };
  for (const Case& c : cases) {
    const PoseVerdict v = w.check(c.pose);
    EXPECT_EQ(v.fault, c.fault) << c.pose.transpose() << ": " << describe(v);
    EXPECT_NE(describe(v).find(c.words), std::string::npos) << describe(v);
  }
}

TEST(ArchiWorkspace, RotatedNacelleTiltsItsJointPointsIntoTheMargins) {
  // At θ = π/2 the joint points are 2d apart in y: a pose valid at θ = 0 can put B34 too flat.
  const ArchiWorkspace w(archiModel());
  const double y_flat = -archiModel().arm_length * std::sin(archiModel().min_arm_angle);
  EXPECT_TRUE(w.check(Pose(1.0, y_flat - 0.03, 0.0)).ok());
  const PoseVerdict v = w.check(Pose(1.0, y_flat - 0.03, kPi / 2));
  EXPECT_EQ(v.fault, PoseFault::kNearFlatArm);
  EXPECT_EQ(v.index, 1);
}

TEST(ArchiWorkspace, StrokeFaultNamesTheDrive) {
  const ArchiWorkspace w(archiModel());
  // Flat arms far right: drive 2 passes its 2.15 m end while drive 1 is still inside.
  const PoseVerdict v = w.check(Pose(1.8, -0.2, 0.0));
  ASSERT_EQ(v.fault, PoseFault::kOutOfStroke) << describe(v);
  EXPECT_EQ(v.index, 1);
  EXPECT_DOUBLE_EQ(v.limit, archiModel().drives[1].stroke_max);
  EXPECT_NE(describe(v).find("drive " + std::to_string(v.index + 1)), std::string::npos);
  // And which end of it.
  EXPECT_NE(describe(v).find("leaves its stroke (end "), std::string::npos) << describe(v);
  const PoseVerdict low = w.check(Pose(0.3, -0.5, 0.0));
  ASSERT_EQ(low.fault, PoseFault::kOutOfStroke) << describe(low);
  EXPECT_NE(describe(low).find("leaves its stroke (start "), std::string::npos) << describe(low);
}

}  // namespace
}  // namespace nacelle::archi
