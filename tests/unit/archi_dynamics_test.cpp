// SPDX-License-Identifier: GPL-3.0-or-later
// ARCHI rigid-body dynamics: the velocity-product term against finite differences, forward and
// inverse dynamics against each other, and the kinetic energy against its parts.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "robots/archi/archi_dynamics.hpp"
#include "support/test_robot.hpp"

namespace nacelle::archi {
namespace {

using testing::archiModel;

TEST(ArchiDynamics, DriveAccelerationMatchesSecondDifferenceOfInverseKinematics) {
  const ArchiDynamics dyn(archiModel());
  testing::RandomArchiPoses poses(50);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const Pose x = poses.next();
    const Pose v(unit(poses.rng()), unit(poses.rng()), 5.0 * unit(poses.rng()));
    const Pose a(10 * unit(poses.rng()), 10 * unit(poses.rng()), 30 * unit(poses.rng()));
    // q(t) along x(t) = x + v t + a t²/2, second central difference at t = 0.
    const double h = 1e-4;
    DriveVector plus, zero, minus;
    ASSERT_TRUE(dyn.kinematics().inverse(x + v * h + a * h * h / 2, plus));
    ASSERT_TRUE(dyn.kinematics().inverse(x, zero));
    ASSERT_TRUE(dyn.kinematics().inverse(x - v * h + a * h * h / 2, minus));
    const DriveVector numeric = (plus - 2 * zero + minus) / (h * h);
    const DriveVector analytic = dyn.driveAcceleration(x, v, a);
    EXPECT_LT((numeric - analytic).norm(), 1e-4 * (1.0 + analytic.norm())) << x.transpose();
  }
}

TEST(ArchiDynamics, ForwardDynamicsInvertsInverseDynamics) {
  const ArchiDynamics dyn(archiModel());
  testing::RandomArchiPoses poses(51);
  for (int n = 0; n < 1000; ++n) {
    const Pose x = poses.next();
    const Pose v(0.8, -0.4, 3.0), a(12.0, -7.0, 40.0);
    const Wrench w = dyn.inverseDynamics(x, v, a);
    // Any drive forces with J_mᵀF = W (here the min-norm ones) give back the acceleration.
    const DriveJacobian jm = dyn.kinematics().jacobian(x);
    const DriveVector f = jm * (jm.transpose() * jm).inverse() * w;
    EXPECT_LT((dyn.forwardDynamics(x, v, f) - a).norm(), 1e-9 * a.norm());
  }
}

TEST(ArchiDynamics, KineticEnergyIsTheSumOfItsBodies) {
  const ArchiModel& m = archiModel();
  const ArchiDynamics dyn(m);
  const Pose x(1.1, -0.55, 0.7), v(0.5, -0.3, 2.0);
  const DriveVector q_dot = dyn.kinematics().jacobian(x) * v;
  const double d = m.nacelle_half_width;
  const double expected = 0.5 * (m.nacelle_mass + 2 * m.arm_mass) * v.head<2>().squaredNorm() +
                          0.5 * (m.nacelle_inertia + 2 * m.arm_mass * d * d) * v.z() * v.z() +
                          0.5 * (m.carriage_mass + 0.5 * m.arm_mass) * q_dot.squaredNorm();
  EXPECT_NEAR(dyn.kineticEnergy(x, v), expected, 1e-12);
}

TEST(ArchiDynamics, TheBlockDiagonalTaskMassIsTheFullProductAndItsInverseInvertsIt) {
  // taskMass and massInverse write out only x's entry and the (y, θ) block, on the strength of
  // J_m's structure; the full product M_x + m_q J_mᵀJ_m, zeros included, must agree.
  const ArchiDynamics dyn(archiModel());
  testing::RandomArchiPoses poses(53);
  for (int n = 0; n < 1000; ++n) {
    const Pose x = poses.next();
    MotionTerms t;
    ASSERT_TRUE(dyn.motionTerms(x, Pose(0.2, -0.1, 1.0), t));
    const Eigen::Matrix3d full = dyn.nacelleMass() + dyn.driveMass() * t.jm.transpose() * t.jm;
    EXPECT_LT((dyn.taskMass(t.jm) - full).norm(), 1e-12 * full.norm()) << x.transpose();
    EXPECT_LT((dyn.massInverse(t).matrix() * full - Eigen::Matrix3d::Identity()).norm(), 1e-12)
        << x.transpose();
    const Wrench w(30.0, -20.0, 5.0);
    EXPECT_LT((dyn.massInverse(t) * w - full.inverse() * w).norm(),
              1e-12 * (full.inverse() * w).norm());
  }
}

TEST(ArchiDynamics, MotionTermsAgreeWithTheSeparateFunctions) {
  const ArchiDynamics dyn(archiModel());
  testing::RandomArchiPoses poses(52);
  for (int n = 0; n < 500; ++n) {
    const Pose x = poses.next(), v(0.3, 0.9, -4.0);
    MotionTerms t;
    ASSERT_TRUE(dyn.motionTerms(x, v, t));
    DriveVector q;
    dyn.kinematics().inverse(x, q);
    EXPECT_LT((t.q - q).norm(), 1e-14);
    EXPECT_LT((t.jm - dyn.kinematics().jacobian(x)).norm(), 1e-13);
    EXPECT_LT((t.drive_velocity - t.jm * v).norm(), 1e-13);
  }
  MotionTerms t;
  EXPECT_FALSE(dyn.motionTerms(Pose(1.0, -0.95, 0.0), Pose::Zero(), t));
}

}  // namespace
}  // namespace nacelle::archi
