// SPDX-License-Identifier: GPL-3.0-or-later
// Minimum Euclidean norm distribution, and the null direction it is built around.
#include <gtest/gtest.h>

#include "distribution/min_euclidean_norm.hpp"
#include "robots/archi/archi_kinematics.hpp"
#include "support/test_robot.hpp"

namespace nacelle::distribution {
namespace {

using testing::archiModel;

TEST(DriveStatics, NullDirectionIsAUnitKernelVector) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(30);
  for (int n = 0; n < 2000; ++n) {
    const DriveStatics s = archiStatics(k.jacobianParts(poses.next()));
    EXPECT_NEAR(s.null_direction.norm(), 1.0, 1e-14);
    EXPECT_LT((s.jm.transpose() * s.null_direction).norm(), 1e-12);
  }
}

TEST(MinEuclideanNorm, SatisfiesStaticsWithNoNullComponent) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(31);
  const MinEuclideanNorm strategy;
  for (int n = 0; n < 5000; ++n) {
    const DriveStatics s = archiStatics(k.jacobianParts(poses.next()));
    const Wrench w = poses.nextWrench(100.0, 10.0);
    DistributionResult r;
    strategy.distribute(s, w, r);
    EXPECT_LE(r.residual, 1e-9 * w.norm());
    EXPECT_LE(std::abs(r.lambda), 1e-9 * r.norm2);
  }
}

TEST(MinEuclideanNorm, IsTheLeastTwoNormOfAllSolutions) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(32);
  std::uniform_real_distribution<double> lambda(-500.0, 500.0);
  for (int n = 0; n < 2000; ++n) {
    const DriveStatics s = archiStatics(k.jacobianParts(poses.next()));
    const Wrench w = poses.nextWrench(100.0, 10.0);
    DistributionResult r;
    MinEuclideanNorm().distribute(s, w, r);
    // Every other solution is r.forces + λ n and must be longer.
    for (int m = 0; m < 5; ++m) {
      const double l = lambda(poses.rng());
      EXPECT_GT((r.forces + l * s.null_direction).norm(), r.norm2 - 1e-12);
    }
  }
}

}  // namespace
}  // namespace nacelle::distribution
