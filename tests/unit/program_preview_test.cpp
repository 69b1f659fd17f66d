// SPDX-License-Identifier: GPL-3.0-or-later
// The preview of an ARCHI program: a step that leaves the workspace is named with its time;
// every strategy's predicted forces come out of the model and agree with what the simulated
// robot then measures; strategy steps change who runs the next moves; the limit question.
#include <gtest/gtest.h>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "program/dextar_program_preview.hpp"
#include "program/program_preview.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::program {
namespace {

using distribution::Strategy;

const config::ArchiConfig& archi() {
  static const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  return c;
}

Program parse(const std::string& steps, int repeat = 1) {
  return config::parseProgram("format: nacelle-program\nversion: 1\nrobot: archi\nrepeat: " +
                                  std::to_string(repeat) + "\nsteps:\n" + steps,
                              "test.yaml", "archi");
}

const archi::Pose kStart = trajectory::archiPaperMove().from();

TEST(ProgramPreview, TheStepThatLeavesTheWorkspaceIsNamedWithItsTime) {
  const archi::ArchiDynamics dynamics(archi().model);
  const Program p = parse(
      "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n"
      "  - dwell: 0.2\n"
      "  - move: {pose: [2.5, -0.6, 0.0], duration: 0.8}\n"
      "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n");
  const ProgramPreview v = previewArchiProgram(p, dynamics, kStart);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.failed_step, 3);
  EXPECT_NEAR(v.failed_time, 1.8, 1e-9) << "reported at the goal, 0.8 + 0.2 + 0.8 s in";
  EXPECT_EQ(v.problem.rfind("step 3 (move) at t = 1.800 s: the goal: ", 0), 0u) << v.problem;
  EXPECT_NE(v.problem.find("stroke"), std::string::npos) << v.problem;
  // A path that leaves the workspace between two good poses is caught on the way.
  const Program through = parse("  - move: {pose: [0.95, -0.5, 1.5708], duration: 0.001}\n");
  const ProgramPreview fast = previewArchiProgram(through, dynamics, archi::Pose(1.35, -0.65, 0.0));
  EXPECT_FALSE(fast.ok);
  EXPECT_EQ(fast.failed_step, 1);
  // At 1 ms the drives would need far more force (at the start) and speed than they have.
  EXPECT_NE(fast.problem.find("drive"), std::string::npos) << fast.problem;
  EXPECT_NE(fast.problem.find("needs"), std::string::npos) << fast.problem;
}

TEST(ProgramPreview, PredictedPeaksMatchWhatTheSimulatedRobotMeasures) {
  // The model's feedforward against the simulated robot (its own masses and friction, the
  // controller's feedback): within 10 % + 5 N per step and strategy, measured on the shipped
  // example; the paper's move is within 5 %.
  const config::ArchiConfig& c = archi();
  const archi::ArchiDynamics dynamics(c.model);
  const Program p =
      config::loadProgram(config::resourceDir() / "programs" / "archi-pick-and-back.yaml");
  const ProgramPreview v = previewArchiProgram(p, dynamics, kStart);
  ASSERT_TRUE(v.ok) << v.problem;
  int moves = 0;
  experiment::MoveRun run;
  for (const StepPreview& s : v.steps) {
    if (s.kind != StepKind::kMove) continue;
    ++moves;
    const Step& step = p.steps[static_cast<std::size_t>(s.step - 1)];
    for (const Strategy strategy : distribution::kAllStrategies) {
      experiment::MoveExperimentSettings settings;
      settings.strategy = strategy;
      settings.settle_time = 0.0;
      experiment::runArchiMove(
          c.model, c.control, c.plant,
          trajectory::CartesianMove(s.from, step.pose,
                                    trajectory::MotionProfile(step.profile, step.duration)),
          settings, run);
      const double predicted = s.load[static_cast<std::size_t>(strategy)].peak_force;
      EXPECT_NEAR(run.summary.peak_force, predicted, 0.10 * predicted + 5.0)
          << "step " << s.step << " " << distribution::strategyName(strategy);
      EXPECT_NEAR(run.summary.rms_force, s.load[static_cast<std::size_t>(strategy)].rms_force,
                  0.10 * predicted + 5.0);
    }
  }
  EXPECT_GE(moves, 4);
  const Program paper = parse("  - move: {pose: [1.35, -0.65, 0.0], duration: 0.4}\n");
  const ProgramPreview pv = previewArchiProgram(paper, dynamics, kStart);
  for (const Strategy strategy : distribution::kAllStrategies) {
    experiment::MoveExperimentSettings settings;
    settings.strategy = strategy;
    experiment::runArchiMove(c.model, c.control, c.plant, trajectory::archiPaperMove(), settings,
                             run);
    EXPECT_NEAR(run.summary.peak_force, pv.total[static_cast<std::size_t>(strategy)].peak_force,
                0.05 * run.summary.peak_force)
        << distribution::strategyName(strategy);
  }
}

TEST(ProgramPreview, StrategyStepsChangeWhoRunsTheNextMovesAndTheLimitQuestionIsAnswered) {
  const archi::ArchiDynamics dynamics(archi().model);
  const Program p = parse(
      "  - move: {pose: [1.35, -0.65, 0.0], duration: 0.4}\n"
      "  - strategy: {name: min-inf}\n"
      "  - move: {pose: [0.95, -0.5, 1.5707963267948966], duration: 0.4}\n");
  PreviewOptions options;
  options.force_limit = 110.0;  // between min-inf's ~98 N and min-2's ~115 N on this move
  const ProgramPreview v = previewArchiProgram(p, dynamics, kStart, options);
  ASSERT_TRUE(v.ok) << v.problem;
  ASSERT_EQ(v.steps.size(), 3u);
  EXPECT_EQ(v.steps[0].runs_with, Strategy::kMinEuclideanNorm);
  EXPECT_EQ(v.steps[2].runs_with, Strategy::kMinInfinityNorm);
  ASSERT_EQ(v.within_limit.size(), 1u);
  EXPECT_EQ(v.within_limit[0], Strategy::kMinInfinityNorm);
  const StrategyLoad& min2 = v.total[static_cast<std::size_t>(Strategy::kMinEuclideanNorm)];
  EXPECT_FALSE(min2.within);
  EXPECT_LT(min2.margin, 0.0);
  EXPECT_GE(min2.peak_drive, 0);
  EXPECT_GT(min2.peak_time, 0.0);
  EXPECT_LT(min2.peak_time, 0.8);
  // min-inf peaks lowest, two-arm highest, as on the paper's move.
  EXPECT_LT(v.total[2].peak_force, v.total[1].peak_force);
  EXPECT_LT(v.total[1].peak_force, v.total[0].peak_force);
}

TEST(ProgramPreview, ARepeatedPassThatStartsWhereTheFirstDidIsCountedNotRecomputed) {
  const archi::ArchiDynamics dynamics(archi().model);
  const Program p = parse(
      "  - move: {pose: [1.35, -0.65, 0.0], duration: 0.4}\n"
      "  - dwell: 0.1\n"
      "  - move: {pose: [0.95, -0.5, 1.5707963267948966], duration: 0.4}\n",
      5);
  const ProgramPreview v = previewArchiProgram(p, dynamics, kStart);
  ASSERT_TRUE(v.ok) << v.problem;
  EXPECT_EQ(v.steps.size(), 3u);
  EXPECT_NEAR(v.duration, 5 * 0.9, 1e-9);
  PreviewOptions keep;
  keep.keep_samples = true;
  const ProgramPreview with_samples = previewArchiProgram(p, dynamics, kStart, keep);
  ASSERT_FALSE(with_samples.samples.empty());
  EXPECT_NEAR(with_samples.samples.back().time, 0.9, 1e-9);
}

TEST(ProgramPreview, ADextarStepOrABadStartIsRefused) {
  const archi::ArchiDynamics dynamics(archi().model);
  Program p = parse("  - dwell: 0.1\n");
  p.steps.push_back(Step{StepKind::kCrossing});
  EXPECT_EQ(previewArchiProgram(p, dynamics, kStart).failed_step, 2);
  const ProgramPreview away =
      previewArchiProgram(parse("  - dwell: 0.1\n"), dynamics, archi::Pose(5.0, 0.0, 0.0));
  EXPECT_FALSE(away.ok);
  EXPECT_EQ(away.problem.rfind("the start pose: ", 0), 0u) << away.problem;
}

struct Dextar {
  config::DextarConfig config = config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  control::FiveBarController controller{config.model, config.control};
  trajectory::FiveBarCheckLimits limits() const {
    trajectory::FiveBarCheckLimits l;
    l.zone = config.control.alpha * config.control.epsilon;
    return l;
  }
  DextarProgramPreview preview(const std::string& steps, five_bar::Point start = kCrossingStart,
                               int mode = 1) const {
    const Program p = config::parseProgram(
        "format: nacelle-program\nversion: 1\nrobot: dextar\nsteps:\n" + steps, "d.yaml", "dextar");
    return previewDextarProgram(p, controller, start, mode, limits());
  }
};

TEST(DextarProgramPreview, TheExampleCrossesAndEveryMoveHasItsTorque) {
  const Dextar d;
  const Program p =
      config::loadProgram(config::resourceDir() / "programs" / "dextar-cross-and-back.yaml");
  const DextarProgramPreview v =
      previewDextarProgram(p, d.controller, kCrossingStart, 1, d.limits());
  ASSERT_TRUE(v.ok) << v.problem;
  ASSERT_EQ(v.steps.size(), 5u);
  EXPECT_EQ(v.steps[1].kind, StepKind::kCrossing);
  EXPECT_DOUBLE_EQ(v.steps[1].duration, kCrossingDuration);
  EXPECT_GT(v.steps[3].peak_torque, 0.1) << "a 2.2 cm move in 0.4 s asks for torque";
  // The moves within nacelle-rt's 90 % check; the program's peak is the crossing's.
  for (const DextarStepPreview& s : v.steps)
    if (s.kind == StepKind::kMove) {
      EXPECT_LT(s.peak_torque, 0.9 * v.torque_limit) << s.step;
    }
  EXPECT_DOUBLE_EQ(v.peak_torque, v.steps[1].peak_torque);
  EXPECT_NEAR(v.duration, 0.5 + 0.8 + 0.3 + 0.4 + 0.4, 1e-9);
}

TEST(DextarProgramPreview, AMoveIntoTheSingularZoneIsNamedWithItsProgramTime) {
  const Dextar d;
  const DextarProgramPreview v = d.preview(
      "  - dwell: 0.5\n"
      "  - move: {pose: [0.0, 0.05], duration: 0.4}\n");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.failed_step, 2);
  EXPECT_GT(v.failed_time, 0.5) << "program time: after the dwell";
  EXPECT_LT(v.failed_time, 0.9);
  EXPECT_NE(v.problem.find("singular zone"), std::string::npos) << v.problem;
}

TEST(DextarProgramPreview, TheCrossingsTorqueIsTheControllersLawAlongIt) {
  // Predicted by the multi-model law followed exactly; the rigid simulated robot, 5 % heavier
  // and with its feedback, asks 9.1 N*m (nacelle-sim run dextar-crossing --loop rigid).
  const Dextar d;
  const DextarProgramPreview v = d.preview("  - crossing: {}\n");
  ASSERT_TRUE(v.ok) << v.problem;
  ASSERT_EQ(v.steps.size(), 1u);
  EXPECT_GT(v.steps[0].peak_torque, 6.0);
  EXPECT_LT(v.steps[0].peak_torque, 9.1);
  EXPECT_GE(v.steps[0].peak_motor, 0);
  EXPECT_DOUBLE_EQ(v.peak_torque, v.steps[0].peak_torque);
}

TEST(DextarProgramPreview, TheCrossingStartsAtP0AndTheOtherModeIsRefused) {
  const Dextar d;
  const DextarProgramPreview away = d.preview(
      "  - move: {pose: [0.02, 0.14], duration: 0.4}\n"
      "  - crossing: {}\n");
  EXPECT_FALSE(away.ok);
  EXPECT_EQ(away.failed_step, 2);
  EXPECT_NE(away.problem.find("move there first"), std::string::npos) << away.problem;
  // A robot tracked in mode −1 may not be sent to a point of mode +1 by a move.
  const DextarProgramPreview other =
      d.preview("  - move: {pose: [0.0, 0.15], duration: 0.4}\n", kCrossingStart, -1);
  EXPECT_FALSE(other.ok);
  EXPECT_NE(other.problem.find("other assembly mode"), std::string::npos) << other.problem;
}

}  // namespace
}  // namespace nacelle::program
