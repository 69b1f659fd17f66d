// SPDX-License-Identifier: GPL-3.0-or-later
// Forward kinematics of ARCHI: round trips, subset against least squares, and the residual as
// a measure of inconsistent drive measurements.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "robots/archi/archi_forward_kinematics.hpp"
#include "robots/archi/normal_matrix.hpp"
#include "support/test_robot.hpp"

namespace nacelle::archi {
namespace {

using testing::archiModel;
using testing::RandomArchiPoses;

double angleDistance(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi));
}

TEST(ArchiForwardKinematics, LeastSquaresRoundTripWithoutGuess) {
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fk(archiModel());
  RandomArchiPoses poses(10);
  for (int n = 0; n < 3000; ++n) {
    const Pose x = poses.next();
    DriveVector q;
    ASSERT_TRUE(k.inverse(x, q));
    const ForwardSolution s = fk.leastSquares(q, std::nullopt);
    ASSERT_EQ(s.status, ForwardStatus::kConverged) << x.transpose();
    EXPECT_NEAR(s.pose.x(), x.x(), 1e-9);
    EXPECT_NEAR(s.pose.y(), x.y(), 1e-9);
    EXPECT_LT(angleDistance(s.pose.z(), x.z()), 1e-9);
    EXPECT_LT(s.residual, 1e-12);
  }
}

TEST(ArchiForwardKinematics, TrackingFromPreviousEstimateConvergesInFewSteps) {
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fk(archiModel());
  // A 2 kHz control loop: the previous estimate is a few µm and mrad away.
  RandomArchiPoses poses(11);
  for (int n = 0; n < 1000; ++n) {
    const Pose x = poses.next();
    DriveVector q;
    ASSERT_TRUE(k.inverse(x, q));
    const ForwardSolution s = fk.leastSquares(q, Pose(x + Pose(1e-3, -1e-3, 2e-3)));
    ASSERT_EQ(s.status, ForwardStatus::kConverged);
    EXPECT_LE(s.iterations, 5);
    EXPECT_LT((s.pose - x).norm(), 1e-9) << "θ must stay continuous with the guess";
  }
}

TEST(ArchiForwardKinematics, EverySubsetAgreesWithLeastSquaresOnAPerfectRobot) {
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fk(archiModel());
  RandomArchiPoses poses(12);
  for (int n = 0; n < 2000; ++n) {
    const Pose x = poses.next();
    DriveVector q;
    ASSERT_TRUE(k.inverse(x, q));
    const ForwardSolution ls = fk.leastSquares(q, std::nullopt);
    for (int omitted = 0; omitted < 4; ++omitted) {
      const ForwardSolution s = fk.subset(q, omitted, ls.pose);
      ASSERT_EQ(s.status, ForwardStatus::kConverged) << "omitted " << omitted;
      EXPECT_LT((s.pose - ls.pose).norm(), 1e-8)
          << "omitted " << omitted << " at " << x.transpose();
      EXPECT_LT(s.residual, 1e-9);
    }
  }
}

TEST(ArchiForwardKinematics, SubsetUnwrapsThetaNearTheReference) {
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fk(archiModel());
  const Pose x(1.2, -0.6, 0.3 + 4.0 * std::numbers::pi);  // two turns on
  DriveVector q;
  ASSERT_TRUE(k.inverse(x, q));
  const ForwardSolution s = fk.subset(q, 1, x + Pose(0, 0, 0.1));
  EXPECT_NEAR(s.pose.z(), x.z(), 1e-9);
}

TEST(ArchiForwardKinematics, ResidualGrowsWithDriveOffsetsAndSubsetsDisagree) {
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fk(archiModel());
  RandomArchiPoses poses(13);
  for (int n = 0; n < 200; ++n) {
    const Pose x = poses.next();
    DriveVector q;
    ASSERT_TRUE(k.inverse(x, q));
    double previous_residual = 0.0;
    for (const double offset : {1e-5, 1e-4, 1e-3}) {
      // An offset on one drive only: the four measurements no longer agree.
      const DriveVector measured = q + DriveVector(0.0, 0.0, offset, 0.0);
      const ForwardSolution ls = fk.leastSquares(measured, x);
      ASSERT_EQ(ls.status, ForwardStatus::kConverged);
      EXPECT_GT(ls.residual, previous_residual);
      // Least squares absorbs the part of the offset a pose change explains (the range of
      // J_m); what is left is its projection onto ker(J_mᵀ): offset·sqrt(P_33).
      const DriveJacobian jm = k.jacobian(x);
      const Eigen::Matrix4d projector =
          Eigen::Matrix4d::Identity() - jm * (jm.transpose() * jm).inverse() * jm.transpose();
      EXPECT_NEAR(ls.residual, offset * std::sqrt(projector(2, 2)),
                  offset * (1e-3 + 50.0 * offset));  // first order in the offset
      previous_residual = ls.residual;
      // The subset without the faulty drive recovers the true pose; the others do not.
      EXPECT_LT((fk.subset(measured, 2, x).pose - x).norm(), 1e-9);
      EXPECT_GT((fk.subset(measured, 0, x).pose - x).norm(), 0.1 * offset);
    }
  }
}

TEST(ArchiForwardKinematics, RefusesImpossibleMeasurements) {
  const ArchiForwardKinematics fk(archiModel());
  // Pair 1 carriages further apart than two arm lengths.
  const DriveVector q(0.1, 2.0, 0.3, 1.7);
  EXPECT_EQ(fk.leastSquares(q, std::nullopt).status, ForwardStatus::kNoSolution);
  EXPECT_EQ(fk.subset(q, 3, Pose::Zero()).status, ForwardStatus::kNoSolution);
  EXPECT_EQ(fk.leastSquares(DriveVector(0.3, std::nan(""), 0.3, 1.7), std::nullopt).status,
            ForwardStatus::kNoSolution);
  EXPECT_EQ(fk.subset(DriveVector(0.3, 1.6, 0.3, 1.7), 4, Pose::Zero()).status,
            ForwardStatus::kNoSolution);
}

TEST(ArchiForwardKinematics, StoppingAfterASmallStepIsAsAccurateAsConfirmingIt) {
  // A control loop's solve: drive readings rounded to the 1 µm count, the guess a period's
  // travel (up to 3 mm, 3 mrad) away. Stopping after a full step below final_step must land
  // where the confirming step (final_step 0: stop only once a step is below 10 pm) lands.
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fast(archiModel());
  ForwardOptions confirming;
  confirming.final_step = 0.0;
  const ArchiForwardKinematics slow(archiModel(), confirming);
  RandomArchiPoses poses(21);
  std::uniform_real_distribution<double> travel(-3e-3, 3e-3);
  int fast_iterations = 0, slow_iterations = 0;
  for (int n = 0; n < 2000; ++n) {
    const Pose x = poses.next();
    DriveVector q;
    ASSERT_TRUE(k.inverse(x, q));
    for (int i = 0; i < 4; ++i) q[i] = 1e-6 * std::round(q[i] / 1e-6);
    const Pose guess = x + Pose(travel(poses.rng()), travel(poses.rng()), travel(poses.rng()));
    const ForwardSolution a = fast.leastSquares(q, guess);
    const ForwardSolution b = slow.leastSquares(q, guess);
    ASSERT_EQ(a.status, ForwardStatus::kConverged);
    ASSERT_EQ(b.status, ForwardStatus::kConverged);
    EXPECT_LT((a.pose - b.pose).norm(), 1e-10) << x.transpose();
    fast_iterations += a.iterations;
    slow_iterations += b.iterations;
  }
  EXPECT_LT(fast_iterations, slow_iterations);
}

TEST(ArchiForwardKinematics, AWarmStartsTrigonometryStaysLibmsOverLongRuns) {
  // A control loop's solves step cos θ and sin θ by series from one solve to the next; every
  // kTrigRefresh steps the next solve takes libm's again. Over 20 000 solves of a nacelle
  // turning back and forth they must stay libm's of the estimate to rounding.
  const ArchiKinematics k(archiModel());
  const ArchiForwardKinematics fk(archiModel());
  ArchiForwardKinematics::WarmStart warm;
  Pose estimate(1.1, -0.55, 0.4);
  double worst = 0.0;
  int most_steps = 0;
  for (int n = 0; n < 20000; ++n) {
    const Pose x(1.1 + 0.05 * std::sin(n * 1e-3), -0.55, 0.4 + 0.3 * std::sin(n * 2e-3));
    DriveVector q;
    ASSERT_TRUE(k.inverse(x, q));
    const ForwardSolution solution = fk.leastSquares(q, estimate, warm);
    ASSERT_EQ(solution.status, ForwardStatus::kConverged);
    estimate = solution.pose;
    worst = std::max({worst, std::abs(warm.cos_theta - std::cos(estimate.z())),
                      std::abs(warm.sin_theta - std::sin(estimate.z()))});
    most_steps = std::max(most_steps, warm.trig_steps);
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_LE(most_steps, ArchiForwardKinematics::kTrigRefresh + ForwardOptions{}.max_iterations);
}

TEST(NormalMatrix, SolvesAsEigensPivotingLdltDoesAndPivotsWhereRankIsLost) {
  const ArchiKinematics k(archiModel());
  RandomArchiPoses poses(3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const DriveJacobian jm = k.jacobian(poses.next());
    const NormalMatrix normal(jm);
    ASSERT_TRUE(normal.positiveDefinite());
    const Eigen::Vector3d b(u(rng), u(rng), u(rng));
    const Eigen::Vector3d reference = (jm.transpose() * jm).ldlt().solve(b);
    EXPECT_LT((normal.solve(b) - reference).norm(), 1e-9 * (1.0 + reference.norm())) << i;
    EXPECT_LT((normal.inverse() * (jm.transpose() * jm) - Eigen::Matrix3d::Identity()).norm(),
              1e-9);
  }
  // Both joint points on the rails' line: the arms lie along it, a drive's motion no longer
  // moves the nacelle in y, and J_m's y column is zero: rank 2. The adjugate would divide by
  // zero; Eigen's LDLT pivots.
  const DriveJacobian rank2 = k.jacobian(Pose(0.3, 0.0, 0.0));
  ASSERT_TRUE(rank2.col(1).isZero());
  const NormalMatrix singular(rank2);
  EXPECT_FALSE(singular.positiveDefinite());
  const Eigen::Vector3d b = rank2.transpose() * DriveVector(1, 2, 3, 4);
  EXPECT_EQ(singular.solve(b), (rank2.transpose() * rank2).ldlt().solve(b));
}

}  // namespace
}  // namespace nacelle::archi
