// SPDX-License-Identifier: GPL-3.0-or-later
// Inverse kinematics and J_m of ARCHI: J_m against finite differences, its factors against
// each other, and the least-squares velocity estimate.
#include <gtest/gtest.h>

#include <numbers>

#include <Eigen/LU>

#include "robots/archi/archi_kinematics.hpp"
#include "support/test_robot.hpp"

namespace nacelle::archi {
namespace {

using testing::archiModel;
using testing::RandomArchiPoses;

TEST(ArchiKinematics, PaperStartPoseDrivePositions) {
  // Hand computation at (0.95, −0.5, π/2): B12 = (0.95, −0.555), B34 = (0.95, −0.445).
  const ArchiKinematics k(archiModel());
  DriveVector q;
  ASSERT_TRUE(k.inverse(Pose(0.95, -0.5, std::numbers::pi / 2), q));
  const double s1 = std::sqrt(0.88 * 0.88 - 0.555 * 0.555);
  const double s2 = std::sqrt(0.88 * 0.88 - 0.445 * 0.445);
  EXPECT_NEAR(q[0], 0.95 - s1, 1e-12);
  EXPECT_NEAR(q[1], 0.95 + s1, 1e-12);
  EXPECT_NEAR(q[2], 0.95 - s2, 1e-12);
  EXPECT_NEAR(q[3], 0.95 + s2, 1e-12);
}

TEST(ArchiKinematics, RefusesUnreachablePose) {
  const ArchiKinematics k(archiModel());
  DriveVector q = DriveVector::Constant(7.0);
  EXPECT_FALSE(k.inverse(Pose(1.0, -0.95, 0.0), q));
  EXPECT_FALSE(k.inverse(Pose(1.0, std::nan(""), 0.0), q));
  EXPECT_EQ(q, DriveVector::Constant(7.0)) << "q must be left untouched";
}

TEST(ArchiKinematics, JacobianMatchesFiniteDifferences) {
  const ArchiKinematics k(archiModel());
  RandomArchiPoses poses(1);
  const double h = 1e-6;
  for (int n = 0; n < 2000; ++n) {
    const Pose x = poses.next();
    const DriveJacobian jm = k.jacobian(x);
    for (int c = 0; c < 3; ++c) {
      DriveVector plus, minus;
      const Pose dx = h * Pose::Unit(c);
      ASSERT_TRUE(k.inverse(x + dx, plus));
      ASSERT_TRUE(k.inverse(x - dx, minus));
      const DriveVector numeric = (plus - minus) / (2 * h);
      for (int r = 0; r < 4; ++r)
        ASSERT_NEAR(jm(r, c), numeric[r], 1e-6 * (1.0 + std::abs(numeric[r])))
            << "pose " << x.transpose() << " entry " << r << "," << c;
    }
  }
}

TEST(ArchiKinematics, FactorsComposeToTheJacobian) {
  const ArchiKinematics k(archiModel());
  RandomArchiPoses poses(2);
  for (int n = 0; n < 500; ++n) {
    const Pose x = poses.next();
    const JacobianParts p = k.jacobianParts(x);
    const VelocityEquation e = k.velocityEquation(x);
    const DriveJacobian jm = k.jacobian(x);
    // Paper: J_m = J_q⁻¹ J_v G; the pair blocks are the diagonal blocks of J_q⁻¹ J_v.
    EXPECT_LT((e.jq.inverse() * e.jv * p.g - jm).norm(), 1e-12);
    EXPECT_LT((p.jm - jm).norm(), 1e-12);
    // Built from the forward kinematics' J_m (same numbers) the parts are the same.
    const JacobianParts from_jm = k.jacobianParts(jm, std::cos(x.z()), std::sin(x.z()));
    EXPECT_EQ(from_jm.pair12, p.pair12);
    EXPECT_EQ(from_jm.pair34, p.pair34);
    EXPECT_EQ(from_jm.jf, p.jf);
    const Eigen::Matrix4d blocks = e.jq.inverse() * e.jv;
    EXPECT_LT((blocks.topLeftCorner<2, 2>() - p.pair12).norm(), 1e-12);
    EXPECT_LT((blocks.bottomRightCorner<2, 2>() - p.pair34).norm(), 1e-12);
    // Rows 1–3 of J_f are Gᵀ: the wrench of the joint forces.
    EXPECT_LT((p.jf.topRows<3>() - p.g.transpose()).norm(), 1e-15);
  }
}

TEST(ArchiKinematics, VelocityEstimateRecoversNacelleVelocity) {
  const ArchiKinematics k(archiModel());
  RandomArchiPoses poses(3);
  for (int n = 0; n < 500; ++n) {
    const Pose x = poses.next();
    const Pose xdot(0.7, -1.2, 3.0);
    const DriveJacobian jm = k.jacobian(x);
    const Pose estimate = ArchiKinematics::nacelleVelocity(jm, jm * xdot);
    EXPECT_LT((estimate - xdot).norm(), 1e-9);
  }
}

TEST(ArchiKinematics, VelocityEstimateIsLeastSquaresForInconsistentDriveVelocities) {
  const ArchiKinematics k(archiModel());
  const Pose x(1.1, -0.55, 0.4);
  const DriveJacobian jm = k.jacobian(x);
  const DriveVector qdot(0.3, -0.2, 0.5, 0.1);  // not in the range of J_m
  const Pose estimate = ArchiKinematics::nacelleVelocity(jm, qdot);
  // The residual of a least-squares solution is orthogonal to the range of J_m.
  EXPECT_LT((jm.transpose() * (qdot - jm * estimate)).norm(), 1e-12);
  EXPECT_GT((qdot - jm * estimate).norm(), 1e-3);
}

}  // namespace
}  // namespace nacelle::archi
