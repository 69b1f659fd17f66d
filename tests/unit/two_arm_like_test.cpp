// SPDX-License-Identifier: GPL-3.0-or-later
// "Two-arm like" distribution: statics exact, and the nacelle squeeze equal to the preload.
#include <gtest/gtest.h>

#include "distribution/two_arm_like.hpp"
#include "robots/archi/archi_kinematics.hpp"
#include "support/test_robot.hpp"

namespace nacelle::distribution {
namespace {

using testing::archiModel;

/// The squeeze (f1 − f2)·u the drive forces put on the nacelle: the joint forces come back
/// from the drive forces through the pair blocks, f_i = K_iᵀ F_pair.
double squeeze(const archi::JacobianParts& p, const DriveVector& forces) {
  const Eigen::Vector2d f1 = p.pair12.transpose() * forces.head<2>();
  const Eigen::Vector2d f2 = p.pair34.transpose() * forces.tail<2>();
  return p.jf.row(3).head<2>().dot(f1 - f2);
}

TEST(TwoArmLike, SatisfiesStaticsAndHoldsThePreload) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(20);
  for (const double preload : {0.0, 25.0, -40.0, 300.0}) {
    const TwoArmLike strategy(preload);
    for (int n = 0; n < 2000; ++n) {
      const archi::Pose x = poses.next();
      const archi::JacobianParts parts = k.jacobianParts(x);
      const DriveStatics statics = archiStatics(parts);
      const Wrench w = poses.nextWrench(100.0, 10.0);
      DistributionResult r;
      strategy.distribute(statics, w, r);
      EXPECT_LE(r.residual, 1e-9 * w.norm()) << x.transpose();
      EXPECT_NEAR(squeeze(parts, r.forces), preload, 1e-9 * (std::abs(preload) + r.norm2));
    }
  }
}

TEST(TwoArmLike, PreloadMovesAlongTheNullSpaceOnly) {
  const archi::ArchiKinematics k(archiModel());
  const DriveStatics statics = archiStatics(k.jacobianParts(archi::Pose(1.1, -0.6, 0.7)));
  const Wrench w(30.0, -80.0, 4.0);
  DistributionResult without, with;
  TwoArmLike(0.0).distribute(statics, w, without);
  TwoArmLike(50.0).distribute(statics, w, with);
  const DriveVector difference = with.forces - without.forces;
  // Parallel to n, and positive along it: a positive preload compresses the nacelle.
  EXPECT_LT((difference - difference.dot(statics.null_direction) * statics.null_direction).norm(),
            1e-9);
  EXPECT_GT(with.lambda, without.lambda);
}

TEST(TwoArmLike, ZeroWrenchZeroPreloadGivesZeroForces) {
  const archi::ArchiKinematics k(archiModel());
  const DriveStatics statics = archiStatics(k.jacobianParts(archi::Pose(1.1, -0.6, 0.7)));
  DistributionResult r;
  TwoArmLike().distribute(statics, Wrench::Zero(), r);
  EXPECT_EQ(r.max_abs, 0.0);
}

}  // namespace
}  // namespace nacelle::distribution
