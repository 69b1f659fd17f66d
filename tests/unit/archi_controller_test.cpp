// SPDX-License-Identifier: GPL-3.0-or-later
// The ARCHI controller on the simulated robot: the paper's move within its goals, the shadow
// strategies, strategy blending, and determinism.
#include <gtest/gtest.h>

#include <cstring>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_move_experiment.hpp"

namespace nacelle::experiment {
namespace {

using distribution::Strategy;

const config::ArchiConfig& shipped() {
  static const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  return c;
}

trajectory::CartesianMove paperMove() {
  return {Pose(0.95, -0.5, std::numbers::pi / 2), Pose(1.35, -0.65, 0.0),
          trajectory::MotionProfile(trajectory::ProfileKind::kSineRamp, 0.4)};
}

MoveRun run(Strategy s, const plant::ArchiPlantSettings& plant = shipped().plant) {
  MoveExperimentSettings settings;
  settings.strategy = s;
  return runArchiMove(shipped().model, shipped().control, plant, paperMove(), settings);
}

TEST(ArchiController, PaperMoveWithinThePapersGoalsForEveryStrategy) {
  for (const Strategy s : distribution::kAllStrategies) {
    const MoveSummary m = run(s).summary;
    EXPECT_TRUE(m.plant_healthy);
    EXPECT_LT(m.max_error_x_mm, 2.5) << distribution::strategyName(s);
    EXPECT_LT(m.max_error_y_mm, 2.5);
    EXPECT_LT(m.max_true_error_xy_mm, 2.5);
    EXPECT_LT(m.max_error_theta_deg, 0.5);
    EXPECT_NEAR(m.peak_accel_g, 1.9, 0.2);
    EXPECT_NEAR(m.peak_speed, 1.6, 0.1);
    EXPECT_GT(m.peak_drive_speed, 2.0);  // the paper: "above 2 m/s"
    EXPECT_LT(m.peak_force, 750.0);
    EXPECT_LT(m.final_error_xy_mm, 0.1);
  }
}

TEST(ArchiController, MinInfinityNormHasTheLowestPeakForce) {
  const double two_arm = run(Strategy::kTwoArmLike).summary.peak_force;
  const double min2 = run(Strategy::kMinEuclideanNorm).summary.peak_force;
  const double min_inf = run(Strategy::kMinInfinityNorm).summary.peak_force;
  EXPECT_LT(min_inf, min2);
  EXPECT_LT(min_inf, two_arm);
}

TEST(ArchiController, StillTracksWithALargerMismatchAndSensorNoise) {
  plant::ArchiPlantSettings plant = shipped().plant;
  plant.mismatch = 0.15;
  plant.position_noise = 2e-6;
  const MoveSummary m = run(Strategy::kMinInfinityNorm, plant).summary;
  EXPECT_LT(std::max(m.max_error_x_mm, m.max_error_y_mm), 2.5);
  EXPECT_LT(m.max_error_theta_deg, 0.5);
}

TEST(ArchiController, AppliesTheSelectedStrategyAndComputesTheOthersOnTheSameWrench) {
  const MoveRun r = run(Strategy::kTwoArmLike);
  for (const MoveSample& s : r.samples) {
    // With no switch in progress the applied forces are exactly the selected strategy's.
    ASSERT_EQ(s.applied, s.strategy_forces[static_cast<int>(Strategy::kTwoArmLike)]);
  }
  // Shadow computations are the same wrench: J_mᵀ F agrees across strategies.
  const config::ArchiConfig& c = shipped();
  control::ArchiController controller(c.model, c.control);
  const archi::ArchiKinematics k(c.model);
  archi::DriveVector q;
  k.inverse(Pose(1.1, -0.55, 0.3), q);
  controller.reset(q);
  trajectory::CartesianSetpoint sp;
  sp.pose = Pose(1.101, -0.551, 0.31);
  sp.acceleration = Pose(5, -3, 20);
  const control::ControlOutput& out = controller.step(q, archi::DriveVector::Zero(), sp);
  const archi::DriveJacobian jm = k.jacobian(controller.estimate());
  for (const auto& result : out.strategies)
    EXPECT_LT((jm.transpose() * result.forces - out.wrench).norm(), 1e-9 * out.wrench.norm());
}

TEST(ArchiController, StrategySwitchWhileMovingIsBlendedWithoutAStep) {
  const config::ArchiConfig& c = shipped();
  const double period = 1.0 / c.control.rate;
  plant::ArchiPlant plant(c.model, c.plant, period);
  control::ArchiController controller(c.model, c.control);
  controller.selectStrategy(Strategy::kTwoArmLike, 0.0);
  controller.setPreload(150.0);  // so the two strategies differ by a lot at the switch
  const trajectory::CartesianMove move = paperMove();
  plant.reset(move.from());
  controller.reset(plant.feedback().position);
  double largest_step = 0.0, largest_step_unblended = 0.0;
  archi::DriveVector previous = archi::DriveVector::Zero();
  const int blend_cycles = static_cast<int>(c.control.strategy_blend / period);
  // Switch in the cruise (0.133–0.267 s), where the forces themselves change slowly.
  const int switch_cycle = 300;
  for (int n = 0; n < 800; ++n) {
    if (n == switch_cycle)
      controller.selectStrategy(Strategy::kMinInfinityNorm, c.control.strategy_blend);
    const auto& out =
        controller.step(plant.feedback().position, plant.feedback().velocity, move.at(n * period));
    if (n >= switch_cycle && n <= switch_cycle + blend_cycles) {
      const double step = (out.applied - previous).cwiseAbs().maxCoeff();
      largest_step = std::max(largest_step, step);
      if (n == switch_cycle) {
        // What an instant switch would have done this cycle.
        largest_step_unblended =
            (out.strategies[static_cast<int>(Strategy::kMinInfinityNorm)].forces - previous)
                .cwiseAbs()
                .maxCoeff();
      }
    }
    previous = out.applied;
    ASSERT_TRUE(plant.step(out.applied));
  }
  EXPECT_EQ(controller.output().blend, 1.0);
  EXPECT_GT(largest_step_unblended, 50.0);  // the strategies really differ at the switch
  EXPECT_LT(largest_step, 0.1 * largest_step_unblended);
}

TEST(ArchiController, DefaultSubstepsGiveTheConvergedResult) {
  // With the encoder's count, eight times finer changes the paper's figures by well under a
  // percent: the count's own spread.
  plant::ArchiPlantSettings fine = shipped().plant;
  fine.substeps = 8 * shipped().plant.substeps;
  for (const Strategy s : distribution::kAllStrategies) {
    const MoveSummary coarse = run(s).summary, converged = run(s, fine).summary;
    EXPECT_NEAR(coarse.peak_force, converged.peak_force, 0.01 * converged.peak_force);
    EXPECT_NEAR(coarse.rms_force, converged.rms_force, 0.005 * converged.rms_force);
    EXPECT_NEAR(coarse.max_true_error_xy_mm, converged.max_true_error_xy_mm, 0.005);
  }
}

TEST(ArchiController, TheShippedStepIsConvergedWellBelowTheEncoderCount) {
  // Without the encoder's count, what is left between the shipped RK4 step and one sixteen
  // times finer is the integration error alone: it must be far below what the 1 µm count
  // moves the same figures (0.1–0.4 % of the peaks, 0.1–1.8 % of the tracking errors).
  plant::ArchiPlantSettings exact = shipped().plant;
  exact.position_resolution = 0.0;
  plant::ArchiPlantSettings fine = exact;
  fine.substeps = 16 * exact.substeps;
  for (const Strategy s : distribution::kAllStrategies) {
    const MoveSummary coarse = run(s, exact).summary, converged = run(s, fine).summary;
    ASSERT_TRUE(coarse.plant_healthy && converged.plant_healthy);
    EXPECT_NEAR(coarse.peak_force, converged.peak_force, 1e-4 * converged.peak_force);
    EXPECT_NEAR(coarse.rms_force, converged.rms_force, 1e-5 * converged.rms_force);
    EXPECT_NEAR(coarse.max_true_error_xy_mm, converged.max_true_error_xy_mm,
                1e-3 * converged.max_true_error_xy_mm);
    EXPECT_NEAR(coarse.max_error_theta_deg, converged.max_error_theta_deg,
                1e-3 * converged.max_error_theta_deg);
  }
}

TEST(ArchiController, RunIsBitForBitDeterministic) {
  const MoveRun a = run(Strategy::kMinInfinityNorm), b = run(Strategy::kMinInfinityNorm);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(
        std::memcmp(a.samples[i].applied.data(), b.samples[i].applied.data(), 4 * sizeof(double)),
        0)
        << "cycle " << i;
    ASSERT_EQ(a.samples[i].actual, b.samples[i].actual);
  }
}

}  // namespace
}  // namespace nacelle::experiment
