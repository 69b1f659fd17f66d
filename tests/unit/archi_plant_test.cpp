// SPDX-License-Identifier: GPL-3.0-or-later
// The simulated ARCHI: energy bookkeeping, friction, amplifier lag and saturation, end stops,
// sensors, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "plant/archi_plant.hpp"
#include "robots/friction.hpp"

namespace nacelle::plant {
namespace {

const config::ArchiConfig& shipped() {
  static const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  return c;
}

constexpr double kPeriod = 5e-4;
const Pose kHome(1.1, -0.55, 0.4);

TEST(ArchiPlant, WithoutForceFrictionBringsTheRobotToRest) {
  ArchiPlant plant(shipped().model, shipped().plant, kPeriod);
  plant.reset(kHome);
  // Push for 50 ms, then let go.
  for (int n = 0; n < 100; ++n) ASSERT_TRUE(plant.step(DriveVector(60, 60, 60, 60)));
  const double moving = plant.kineticEnergy();
  ASSERT_GT(moving, 0.05);
  double previous = moving;
  for (int n = 0; n < 4000; ++n) {
    ASSERT_TRUE(plant.step(DriveVector::Zero()));
    // The amplifiers' lag still pushes for a few cycles; after that energy only falls.
    if (n > 10) {
      EXPECT_LE(plant.kineticEnergy(), previous * (1.0 + 1e-9));
    }
    previous = plant.kineticEnergy();
  }
  EXPECT_LT(plant.kineticEnergy(), 1e-6 * moving);
}

TEST(ArchiPlant, WorkDoneEqualsKineticEnergyGained) {
  // Energy balance: amplifier work − friction losses = ΔT, to integration error.
  ArchiPlant plant(shipped().model, shipped().plant, kPeriod);
  plant.reset(kHome);
  for (int n = 0; n < 200; ++n) {
    const double t = n * kPeriod;
    ASSERT_TRUE(plant.step(DriveVector(80 * std::sin(20 * t), -50.0, 40 * std::cos(15 * t), 30.0)));
  }
  const double balance = plant.amplifierWork() - plant.dissipated();
  ASSERT_GT(plant.kineticEnergy(), 0.1);
  EXPECT_NEAR(balance, plant.kineticEnergy(), 1e-6 * plant.kineticEnergy());
}

TEST(ArchiPlant, AmplifierForceLagsAndSaturates) {
  ArchiPlantSettings settings = shipped().plant;
  ArchiPlant plant(shipped().model, settings, kPeriod);
  plant.reset(kHome);
  plant.step(DriveVector(5000, 0, 0, 0));  // far beyond 750 N
  const double tau = 1.0 / (2.0 * std::numbers::pi * settings.force_bandwidth);
  // First order: after one period the force is (1 − e^{−T/τ}) of the saturated command.
  EXPECT_NEAR(plant.actualForce()[0], 750.0 * (1.0 - std::exp(-kPeriod / tau)), 1e-9);
  for (int n = 0; n < 20; ++n) plant.step(DriveVector(5000, 0, 0, 0));
  EXPECT_NEAR(plant.actualForce()[0], 750.0, 1e-6);
  EXPECT_LE(plant.actualForce().cwiseAbs().maxCoeff(), 750.0 + 1e-9);
}

TEST(ArchiPlant, EndStopHoldsACarriageAtItsStroke) {
  ArchiPlant plant(shipped().model, shipped().plant, kPeriod);
  plant.reset(kHome);
  // Drive everything to −x hard for a second: drive 1 or 3 meets its lower end stop.
  for (int n = 0; n < 2000; ++n) ASSERT_TRUE(plant.step(DriveVector(-300, -300, -300, -300)));
  const DriveVector q = plant.trueDrivePositions();
  const double lowest = std::min(q[0] - shipped().model.drives[0].stroke_min,
                                 q[2] - shipped().model.drives[2].stroke_min);
  EXPECT_LT(lowest, 0.0);    // pressed into the stop
  EXPECT_GT(lowest, -2e-3);  // by less than 2 mm: 1200 N against 1e6 N/m
  EXPECT_LT(plant.trueVelocity().head<2>().norm(), 1e-3);
}

TEST(ArchiPlant, SpeedLimiterCapsDriveSpeed) {
  ArchiPlant plant(shipped().model, shipped().plant, kPeriod);
  ASSERT_TRUE(plant.reset(Pose(1.0, -0.4, 0.0)));
  double fastest = 0.0;
  // 0.26 m of run-up before drive 4's stroke ends: unlimited, 700 N would reach ~4.9 m/s.
  for (int n = 0; n < 400 && plant.trueDrivePositions().maxCoeff() < 2.1; ++n) {
    ASSERT_TRUE(plant.step(DriveVector(700, 700, 700, 700)));
    fastest = std::max(fastest, plant.trueDriveVelocities().cwiseAbs().maxCoeff());
  }
  EXPECT_GT(fastest, 2.4);
  EXPECT_LT(fastest, 2.5 + 0.06);
}

TEST(ArchiPlant, SensorsReadQuantisedWithOffsets) {
  const ArchiPlantSettings& s = shipped().plant;
  ArchiPlant plant(shipped().model, s, kPeriod);
  plant.reset(kHome);
  const DriveFeedback f = plant.feedback();
  for (int i = 0; i < 4; ++i) {
    const double counts = f.position[i] / s.position_resolution;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
    EXPECT_NEAR(f.position[i], plant.trueDrivePositions()[i] + s.drive_offsets[i],
                0.5 * s.position_resolution + 1e-12);
  }
}

TEST(ArchiPlant, IsBitForBitDeterministicWithNoise) {
  ArchiPlantSettings s = shipped().plant;
  s.position_noise = 2e-6;
  const auto run = [&] {
    ArchiPlant plant(shipped().model, s, kPeriod);
    plant.reset(kHome);
    std::vector<double> trace;
    for (int n = 0; n < 300; ++n) {
      plant.step(DriveVector(30, -20, 10, 5));
      for (int i = 0; i < 4; ++i) trace.push_back(plant.feedback().position[i]);
    }
    return trace;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(ArchiPlant, SteppedTrigonometryKeepsTheDrivesOnTheirKinematicsOverLongRuns) {
  // The plant steps cos θ and sin θ from one state to the next and takes libm's every 64th
  // step; the drive positions it reports come from that trigonometry. Over ten simulated
  // seconds of turning they must stay on the inverse kinematics of the true pose (libm's
  // trigonometry) to rounding: a wrong step, or a chain that drifted, would show here.
  ArchiPlant plant(shipped().model, shipped().plant, kPeriod);
  ASSERT_TRUE(plant.reset(kHome));
  const archi::ArchiKinematics kinematics(plant.model());
  double lowest = kHome.z(), highest = kHome.z(), worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double push = 40.0 * std::sin(2.0 * 3.14159 * 1.5 * n * kPeriod);
    ASSERT_TRUE(plant.step(DriveVector(push, push, -push, -push)));
    DriveVector q;
    ASSERT_TRUE(kinematics.inverse(plant.truePose(), q));
    worst = std::max(worst, (plant.trueDrivePositions() - q).cwiseAbs().maxCoeff());
    lowest = std::min(lowest, plant.truePose().z());
    highest = std::max(highest, plant.truePose().z());
  }
  EXPECT_GT(highest - lowest, 0.05) << "the nacelle hardly turned: a weak check";
  EXPECT_LT(worst, 1e-14);
}

TEST(ArchiPlant, RefusesToStartOutsideItsStrokesOrReach) {
  ArchiPlant plant(shipped().model, shipped().plant, kPeriod);
  EXPECT_FALSE(plant.reset(Pose(0.75, -0.4, 0.0)));  // drive 1 below its stroke
  EXPECT_FALSE(plant.healthy());
  EXPECT_FALSE(plant.step(DriveVector::Zero()));
  EXPECT_FALSE(plant.reset(Pose(1.0, -0.95, 0.0)));
  EXPECT_TRUE(plant.reset(kHome));
}

TEST(ArchiPlant, TrueModelIsHeavierByTheMismatch) {
  const archi::ArchiModel m = trueModel(shipped().model, 0.05);
  EXPECT_DOUBLE_EQ(m.carriage_mass, shipped().model.carriage_mass * 1.05);
  EXPECT_DOUBLE_EQ(m.coulomb_friction, shipped().model.coulomb_friction * 1.05);
  EXPECT_DOUBLE_EQ(m.arm_length, shipped().model.arm_length);
}

TEST(ArchiPlant, MassAndFrictionScalesActApart) {
  // A study's uncertainty draws them apart: the masses must move the robot's inertia and
  // leave its friction, and the other way round.
  ArchiPlantSettings heavy = shipped().plant, sticky = shipped().plant;
  heavy.mass_scale = 1.2;
  sticky.friction_scale = 1.5;
  const ArchiPlant nominal(shipped().model, shipped().plant, kPeriod);
  const ArchiPlant heavier(shipped().model, heavy, kPeriod);
  const ArchiPlant stickier(shipped().model, sticky, kPeriod);
  EXPECT_DOUBLE_EQ(heavier.model().nacelle_mass, nominal.model().nacelle_mass * 1.2);
  EXPECT_DOUBLE_EQ(heavier.model().nacelle_inertia, nominal.model().nacelle_inertia * 1.2);
  EXPECT_DOUBLE_EQ(heavier.model().coulomb_friction, nominal.model().coulomb_friction);
  EXPECT_DOUBLE_EQ(stickier.model().viscous_friction, nominal.model().viscous_friction * 1.5);
  EXPECT_DOUBLE_EQ(stickier.model().carriage_mass, nominal.model().carriage_mass);
  // And the physics follows: the same push moves the heavier robot less far.
  ArchiPlant a(shipped().model, shipped().plant, kPeriod), b(shipped().model, heavy, kPeriod);
  ASSERT_TRUE(a.reset(kHome) && b.reset(kHome));
  for (int n = 0; n < 40; ++n)
    ASSERT_TRUE(a.step(DriveVector(60, 60, 60, 60)) && b.step(DriveVector(60, 60, 60, 60)));
  EXPECT_GT(a.kineticEnergy(), 1.05 * b.kineticEnergy());
}

/// A plant whose drives differ from each other, as a real robot's do.
ArchiPlantSettings unequalDrives() {
  ArchiPlantSettings s = shipped().plant;
  s.values.carriage_mass = DriveVector(2.9, 3.4, 3.15, 3.6);
  s.values.nacelle_mass = 1.5;
  s.values.viscous_friction = DriveVector(6.0, 11.0, 8.0, 9.5);
  s.values.coulomb_friction = DriveVector(4.0, 7.5, 6.0, 5.0);
  s.values.force_gain = DriveVector(1.0, 0.95, 1.04, 0.98);
  return s;
}

TEST(ArchiPlant, UnequalDrivesObeyTheirOwnEquationsOfMotion) {
  // Each drive's mass and friction, and the amplifiers' gains, in the equation identification
  // fits: M_x ẍ + J_mᵀ (M_q q̈ + F_v q̇ + F_c sgn q̇) = J_mᵀ F, F the force reaching the carriages.
  const ArchiPlantSettings settings = unequalDrives();
  ArchiPlant plant(shipped().model, settings, kPeriod);
  ASSERT_TRUE(plant.reset(kHome));
  const ArchiPlantTruth& t = plant.truth();
  EXPECT_EQ(t.carriage_mass, *settings.values.carriage_mass);
  const double d = plant.model().nacelle_half_width;
  const double m_t = t.nacelle_mass + 2 * t.arm_mass;
  const Eigen::Vector3d m_x(m_t, m_t, t.nacelle_inertia + 2 * t.arm_mass * d * d);
  const DriveVector m_q = t.carriage_mass + DriveVector::Constant(t.arm_mass / 2);
  const archi::ArchiKinematics kinematics(plant.model());
  DriveVector command;
  for (int n = 0; n < 300; ++n) {
    const double time = n * kPeriod;
    command << 90 * std::sin(25 * time), -60 + 30 * time, 70 * std::cos(18 * time), 40.0;
    ASSERT_TRUE(plant.step(command));
    if (n % 50 != 49) continue;
    const Pose x = plant.truePose(), v = plant.trueVelocity(), a = plant.trueAcceleration();
    const archi::DriveJacobian jm = kinematics.jacobian(x);
    const DriveVector q_dot = jm * v;
    const archi::ArchiDynamics nominal(plant.model());
    const DriveVector q_ddot = nominal.driveAcceleration(x, v, a);
    DriveVector sign;
    for (int i = 0; i < 4; ++i) sign[i] = friction::smoothSign(q_dot[i]);
    const DriveVector drive_side = m_q.cwiseProduct(q_ddot) +
                                   t.viscous_friction.cwiseProduct(q_dot) +
                                   t.coulomb_friction.cwiseProduct(sign);
    const Eigen::Vector3d lhs = m_x.cwiseProduct(a) + jm.transpose() * drive_side;
    const Eigen::Vector3d rhs = jm.transpose() * plant.actualForce();
    EXPECT_LT((lhs - rhs).norm(), 1e-9 * rhs.norm()) << "at step " << n;
  }
  // The amplifiers settle to the command times their gain.
  for (int n = 0; n < 40; ++n) ASSERT_TRUE(plant.step(DriveVector(50, -50, 50, -50)));
  const DriveVector expected = t.force_gain.cwiseProduct(DriveVector(50, -50, 50, -50));
  EXPECT_LT((plant.actualForce() - expected).norm(), 1e-6);
}

TEST(ArchiPlant, UnequalDrivesKeepTheEnergyBalance) {
  ArchiPlant plant(shipped().model, unequalDrives(), kPeriod);
  plant.reset(kHome);
  for (int n = 0; n < 200; ++n) {
    const double t = n * kPeriod;
    ASSERT_TRUE(plant.step(DriveVector(80 * std::sin(20 * t), -50.0, 40 * std::cos(15 * t), 30.0)));
  }
  ASSERT_GT(plant.kineticEnergy(), 0.1);
  EXPECT_NEAR(plant.amplifierWork() - plant.dissipated(), plant.kineticEnergy(),
              1e-6 * plant.kineticEnergy());
}

}  // namespace
}  // namespace nacelle::plant
