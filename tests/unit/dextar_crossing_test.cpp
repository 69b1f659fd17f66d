// The DexTAR paper's crossing on the simulated robot, and what the overconstraint does to it.
//
// Measured (nacelle-sim run dextar-crossing [--eta -2,2], shipped dextar.yaml, plant +5 %):
//   η = 0:        crosses twice and returns, max joint error 0.16°, saturated 6 ms.
//   η = [−2, 2]:  crosses too (0.16°), but lags more after the crossing and saturates 10 ms,
//                 asking up to 11.7 N·m. The paper's robot blocked; this rigid model needs a
//                 slower crossing for η to block it: at 0.11 m/s, η = [−2, 2] fails while η = 0
//                 and η = [2, −2] cross. See the crossing map.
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

CrossingRun run(const five_bar::Joints& eta, double duration = 0.8) {
  CrossingSettings s;
  s.eta = eta;
  s.duration = duration;
  s.crossing_time = 0.375 * duration;
  return runCrossing(dextar().model, dextar().control, dextar().plant, s);
}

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

}  // namespace
}  // namespace nacelle::experiment
