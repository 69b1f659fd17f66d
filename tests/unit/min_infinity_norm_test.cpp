// SPDX-License-Identifier: GPL-3.0-or-later
// Minimum infinity norm distribution against an exact LP (GLPK), on random, degenerate and
// near-singular problems.
#include <gtest/gtest.h>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "robots/archi/archi_kinematics.hpp"
#include "support/lp_min_infinity_norm.hpp"
#include "support/test_robot.hpp"

namespace nacelle::distribution {
namespace {

using testing::archiModel;

void expectMatchesLp(const DriveStatics& s, const Wrench& w, const char* what) {
  DistributionResult r;
  MinInfinityNorm().distribute(s, w, r);
  const testing::LpSolution lp = testing::lpMinInfinityNorm(s.jm, w, /*exact=*/true);
  ASSERT_TRUE(lp.ok) << what;
  EXPECT_LE(r.residual, 1e-9 * std::max(w.norm(), 1e-300)) << what;
  EXPECT_NEAR(r.max_abs, lp.max_abs, 1e-9 * lp.max_abs + 1e-300)
      << what << " wrench " << w.transpose();
}

TEST(MinInfinityNorm, MatchesExactLpOnRandomProblems) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(40);
  for (int n = 0; n < 10000; ++n) {
    const DriveStatics s = archiStatics(k.jacobianParts(poses.next()));
    expectMatchesLp(s, poses.nextWrench(100.0, 10.0), "random");
  }
}

TEST(MinInfinityNorm, MatchesExactLpNearPairSingularities) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(41);
  for (int n = 0; n < 2000; ++n) {
    const DriveStatics s = archiStatics(k.jacobianParts(poses.nextNearMargin(1e-3)));
    expectMatchesLp(s, poses.nextWrench(100.0, 10.0), "near margin");
  }
}

TEST(MinInfinityNorm, MatchesExactLpOnDegenerateWrenches) {
  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(42);
  for (int n = 0; n < 2000; ++n) {
    const archi::Pose x = poses.next();
    const DriveStatics s = archiStatics(k.jacobianParts(x));
    // Pure forces, pure moments, axis-aligned wrenches: several drives tie at the optimum.
    const Wrench cases[] = {Wrench(100, 0, 0), Wrench(0, 100, 0), Wrench(0, 0, 10),
                            Wrench(50, 50, 0), Wrench(1e-9, 0, 0)};
    for (const Wrench& w : cases) expectMatchesLp(s, w, "degenerate");
  }
}

TEST(MinInfinityNorm, ZeroWrenchGivesZeroForces) {
  const archi::ArchiKinematics k(archiModel());
  const DriveStatics s = archiStatics(k.jacobianParts(archi::Pose(1.2, -0.6, 0.2)));
  DistributionResult r;
  MinInfinityNorm().distribute(s, Wrench::Zero(), r);
  EXPECT_EQ(r.max_abs, 0.0);
  EXPECT_EQ(r.lambda, 0.0);
}

TEST(MinInfinityNorm, NeverWorseThanMinTwoAndTiesBreakToLeastTwoNorm) {
  // Hand-made problem with a flat optimum: n = (1, 0, 0, 0)/1 leaves drives 2–4 fixed, so every
  // λ with |f0_1 + λ| ≤ max(|f0_2|, |f0_3|, |f0_4|) is optimal; the least 2-norm one is λ = 0
  // when f0_1 is inside, else the interval end nearest 0.
  const DriveVector n(1, 0, 0, 0);
  EXPECT_EQ(MinInfinityNorm::optimalLambda(DriveVector(0.5, 2.0, -1.0, 0.3), n), 0.0);
  EXPECT_DOUBLE_EQ(MinInfinityNorm::optimalLambda(DriveVector(5.0, 2.0, -1.0, 0.3), n), -3.0);
  EXPECT_DOUBLE_EQ(MinInfinityNorm::optimalLambda(DriveVector(-5.0, 2.0, -1.0, 0.3), n), 3.0);

  const archi::ArchiKinematics k(archiModel());
  testing::RandomArchiPoses poses(43);
  for (int m = 0; m < 2000; ++m) {
    const DriveStatics s = archiStatics(k.jacobianParts(poses.next()));
    const Wrench w = poses.nextWrench(100.0, 10.0);
    DistributionResult inf, two;
    MinInfinityNorm().distribute(s, w, inf);
    MinEuclideanNorm().distribute(s, w, two);
    EXPECT_LE(inf.max_abs, two.max_abs * (1 + 1e-12));
    EXPECT_GE(inf.norm2, two.norm2 * (1 - 1e-12));
  }
}

TEST(MinInfinityNorm, IsDeterministicAndContinuousInTheWrench) {
  const archi::ArchiKinematics k(archiModel());
  const DriveStatics s = archiStatics(k.jacobianParts(archi::Pose(1.1, -0.55, 0.9)));
  DistributionResult a, b, c;
  MinInfinityNorm().distribute(s, Wrench(40, -70, 3), a);
  MinInfinityNorm().distribute(s, Wrench(40, -70, 3), b);
  EXPECT_EQ(a.forces, b.forces);
  MinInfinityNorm().distribute(s, Wrench(40 + 1e-6, -70, 3), c);
  EXPECT_LT((c.forces - a.forces).norm(), 1e-4);
}

}  // namespace
}  // namespace nacelle::distribution
