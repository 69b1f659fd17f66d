// SPDX-License-Identifier: GPL-3.0-or-later
// The DexTAR paper's crossing on the simulated robot, and what the overconstraint does to it.
//
// Rigid links (nacelle-sim run dextar-crossing --loop rigid [--eta -2,2], plant +5 %):
//   η = 0:        crosses twice and returns, max joint error 0.16°, saturated 6 ms.
//   η = [−2, 2]:  crosses too (0.16°), but lags more after the crossing and saturates 10 ms,
//                 asking up to 11.7 N·m. The paper's robot blocked; this rigid model needs a
//                 slower crossing for η to block it: at 0.11 m/s, η = [−2, 2] fails while η = 0
//                 and η = [2, −2] cross. See the crossing map.
// Compliant loop (the shipped dextar.yaml, k_eff 0.93 N/µm from its stiffness budget):
//   both η cross at the paper's speed, over k_eff × 0.1 to × 10, with nacelle-rt's coasting
//   mode tracker; the estimate parts from the truth by up to 5 mm near the line. With a
//   velocity-only tracker the compressed loop's forward-kinematics gap loses the assembly mode:
//   at k_eff × 3, η = [−2, 2] fails while η = 0 and η = [2, −2] cross — the paper's pattern.
#include <gtest/gtest.h>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "experiment/dextar_crossing_experiment.hpp"

namespace nacelle::experiment {
namespace {

const config::DextarConfig& dextar() {
  static const config::DextarConfig c =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  return c;
}

struct Loop {
  double stiffness_scale = 0.0;  ///< of the budget's k_eff; 0: rigid links
  bool velocity_tracker = false;
  int substeps = 0;  ///< 0: the configuration's
};

CrossingRun run(const five_bar::Joints& eta, double duration = 0.8, Loop loop = {}) {
  CrossingSettings s;
  s.eta = eta;
  s.duration = duration;
  s.crossing_time = 0.375 * duration;
  plant::FiveBarPlantParameters plant = dextar().plant;
  plant.loop_stiffness = loop.stiffness_scale * dextar().loop_stiffness;
  if (loop.substeps > 0) plant.substeps = loop.substeps;
  control::FiveBarControlSettings control = dextar().control;
  if (loop.velocity_tracker) control.mode_zone_half_width = 0.0;
  return runCrossing(dextar().model, control, plant, s);
}

const five_bar::Joints kPaperEta(-2.0, 2.0);

TEST(DextarCrossing, CancelledOverconstraintCrossesTwiceAndReturnsUnderTheDefaultMismatch) {
  ASSERT_GT(dextar().mismatch, 0.0);  // the plant is not the controller's model
  const CrossingRun r = run(five_bar::Joints::Zero());
  const CrossingSummary& m = r.summary;
  EXPECT_TRUE(m.plant_healthy);
  EXPECT_TRUE(m.crossed);
  EXPECT_EQ(m.assembly_mode_changes, 2);
  EXPECT_LT(m.max_joint_error_deg, 2.0);  // the target
  EXPECT_LT(m.final_joint_error_deg, 0.2);
  EXPECT_LT(m.min_abs_delta, 0.01);  // it really went through the singularity
  EXPECT_EQ(m.mode_estimate_errors, 0);
  EXPECT_NEAR(m.crossing_speed, 0.436, 0.01);
  // Both crossings near the planned times, 0.3 s and 0.5 s.
  std::vector<double> times;
  for (std::size_t k = 1; k < r.samples.size(); ++k)
    if (r.samples[k].assembly_mode != r.samples[k - 1].assembly_mode)
      times.push_back(r.samples[k].time);
  ASSERT_EQ(times.size(), 2U);
  EXPECT_NEAR(times[0], 0.3, 0.01);
  EXPECT_NEAR(times[1], 0.5, 0.01);
}

TEST(DextarCrossing, ThePapersOverconstraintLoadsTheMotorsButThisRigidModelStillCrosses) {
  const CrossingSummary zero = run(five_bar::Joints::Zero()).summary;
  const CrossingSummary paper = run(five_bar::Joints(-2.0, 2.0)).summary;
  // What η = [−2, 2] does here: more torque asked, longer saturation, a larger platform lag ...
  EXPECT_GT(paper.max_abs_torque, zero.max_abs_torque + 1.5);
  EXPECT_GT(paper.saturated_ms, zero.saturated_ms);
  EXPECT_GT(paper.max_position_error_mm, zero.max_position_error_mm * 1.1);
  // ... and still the crossing works: the rigid plant's only path for an internal load to the
  // platform is the geometric stiffness of the compressed links, a hill the 0.44 m/s crossing
  // climbs. (The paper's robot blocked; see the note on issue 6.)
  EXPECT_TRUE(paper.crossed);
  EXPECT_LT(paper.max_joint_error_deg, 2.0);
}

TEST(DextarCrossing, CompressingOverconstraintBlocksASlowCrossingAndTensionDoesNot) {
  // At 0.11 m/s the kinetic energy along the uncontrollable direction is 16× smaller.
  const CrossingRun slow_zero = run(five_bar::Joints::Zero(), 3.2);
  const CrossingRun slow_paper = run(five_bar::Joints(-2.0, 2.0), 3.2);
  const CrossingRun slow_tension = run(five_bar::Joints(2.0, -2.0), 3.2);
  EXPECT_NEAR(slow_zero.summary.crossing_speed, 0.109, 0.005);
  EXPECT_TRUE(slow_zero.summary.crossed);
  EXPECT_TRUE(slow_tension.summary.crossed);
  EXPECT_FALSE(slow_paper.summary.crossed);
  // Failing to cross leaves the platform in the other assembly mode, far from the path.
  EXPECT_GT(slow_paper.summary.max_position_error_mm, 20.0);
}

TEST(DextarCrossing, TheRigidResultsAreTheOnesRecordedBeforeTheLoopBecameCompliant) {
  // nacelle-sim run dextar-crossing --json on the rigid plant before issue 14 (commit b3fe75f).
  const CrossingSummary zero = run(five_bar::Joints::Zero()).summary;
  const CrossingSummary paper = run(kPaperEta).summary;
  EXPECT_EQ(zero.assembly_mode_changes, 2);
  EXPECT_NEAR(zero.max_joint_error_deg, 0.163341, 1e-5);
  EXPECT_NEAR(zero.max_abs_torque, 9.064480, 1e-5);
  EXPECT_EQ(zero.saturated_ms, 6.0);
  EXPECT_EQ(zero.mode_estimate_errors, 0);
  EXPECT_NEAR(paper.max_joint_error_deg, 0.158477, 1e-5);
  EXPECT_NEAR(paper.max_abs_torque, 11.650871, 1e-5);
  EXPECT_EQ(paper.saturated_ms, 10.0);
  EXPECT_EQ(paper.max_chain_compression, 0.0);
}

TEST(DextarCrossing, ACompliantLoopCrossesWithBothEtasOverTheStiffnessRange) {
  // The shipped configuration is the compliant one.
  ASSERT_TRUE(dextar().compliant_loop);
  for (double scale : {0.1, 0.3, 1.0, 3.0, 10.0})
    for (const five_bar::Joints& eta : {five_bar::Joints(0.0, 0.0), kPaperEta}) {
      const CrossingSummary m = run(eta, 0.8, {scale, false}).summary;
      SCOPED_TRACE(testing::Message() << "k x " << scale << ", eta " << eta.transpose());
      EXPECT_TRUE(m.plant_healthy);
      EXPECT_TRUE(m.crossed);
      EXPECT_EQ(m.assembly_mode_changes, 2);
      EXPECT_LT(m.max_joint_error_deg, 2.0);
      // The tracked mode flips a few ms after the true one at each crossing, never more.
      EXPECT_LE(m.longest_mode_mismatch_ms, 10.0);
      EXPECT_GT(m.max_chain_compression, 10.0);  // the loop really is loaded
    }
}

TEST(DextarCrossing, TheCompliantResultHoldsWithFourTimesTheSubSteps) {
  // The springs' step: h·ω ≤ 0.3 (10 sub-steps per 1 ms at the budget's k_eff). Four times
  // finer gives the same crossing, the same joint error and chain load to a few per cent.
  for (const five_bar::Joints& eta : {five_bar::Joints(0.0, 0.0), kPaperEta}) {
    const CrossingSummary base = run(eta, 0.8, {1.0, false, 0}).summary;
    const CrossingSummary fine = run(eta, 0.8, {1.0, false, 40}).summary;
    SCOPED_TRACE(testing::Message() << "eta " << eta.transpose());
    EXPECT_EQ(fine.crossed, base.crossed);
    EXPECT_EQ(fine.assembly_mode_changes, base.assembly_mode_changes);
    EXPECT_NEAR(fine.max_joint_error_deg, base.max_joint_error_deg,
                0.05 * base.max_joint_error_deg);
    EXPECT_NEAR(fine.max_chain_compression, base.max_chain_compression,
                0.1 * base.max_chain_compression);
  }
}

TEST(DextarCrossing, WithACompliantLoopTheEstimateIsNotTheTruthNearTheLine) {
  const CrossingRun compliant = run(kPaperEta, 0.8, {1.0, false});
  const CrossingRun rigid = run(kPaperEta);
  // Nominal forward kinematics of a compressed loop: millimetres off near the singular line.
  EXPECT_GT(compliant.summary.max_estimate_error_mm, 2.0);
  EXPECT_LT(rigid.summary.max_estimate_error_mm, 0.5);
  // Far from the line they agree to the chains' deflection, tens of µm.
  for (const CrossingSample& s : compliant.samples)
    if (std::abs(s.line_distance) > 0.04) {
      ASSERT_LT((s.estimate - s.actual).norm(), 1e-4) << "t = " << s.time;
    }
}

TEST(DextarCrossing, AVelocityOnlyTrackerLosesTheModeUnderTheCompressingEta) {
  // k_eff × 3: the paper's pattern — η = 0 and the tension sign cross, η = [−2, 2] does not.
  const CrossingRun paper = run(kPaperEta, 0.8, {3.0, true});
  EXPECT_TRUE(run(five_bar::Joints::Zero(), 0.8, {3.0, true}).summary.crossed);
  EXPECT_TRUE(run(-kPaperEta, 0.8, {3.0, true}).summary.crossed);
  const CrossingSummary& m = paper.summary;
  EXPECT_FALSE(m.crossed);
  // Where it starts: the true platform goes through the line at the first crossing ...
  EXPECT_EQ(m.assembly_mode_changes, 1);
  EXPECT_LT(m.min_line_distance_mm, 0.5);
  // ... while the estimate never reaches it (the compressed loop's gap) and keeps the old mode,
  EXPECT_GT(m.min_line_distance_estimate_mm, 0.5);
  EXPECT_FALSE(m.mode_tracking_matched);
  EXPECT_GT(m.longest_mode_mismatch_ms, 300.0);
  // ... so the joints track their setpoints (small error) with the platform in the mirror mode.
  EXPECT_LT(m.max_joint_error_deg, 2.0);
  EXPECT_GT(m.max_position_error_mm, 100.0);
  // And with the coasting tracker the same robot crosses.
  EXPECT_TRUE(run(kPaperEta, 0.8, {3.0, false}).summary.crossed);
}

}  // namespace
}  // namespace nacelle::experiment
