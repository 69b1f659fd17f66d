// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/run_commands.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "distribution/min_infinity_norm.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "plots/move_figures.hpp"
#include "sim/dextar_commands.hpp"
#include "sim/json_output.hpp"
#include "sim/move_csv.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"
#include "sim/robot_options.hpp"
#include "trajectory/archi_paper_move.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle::sim {
namespace {

using archi::Pose;
using distribution::Strategy;
using nlohmann::json;

json summaryJson(const experiment::MoveSummary& m) {
  return {{"peak_force", m.peak_force},
          {"peak_force_per_drive", toJson(m.peak_force_per_drive)},
          {"rms_force", m.rms_force},
          {"max_error_xy_mm", std::max(m.max_error_x_mm, m.max_error_y_mm)},
          {"max_error_x_mm", m.max_error_x_mm},
          {"max_error_y_mm", m.max_error_y_mm},
          {"max_error_theta_deg", m.max_error_theta_deg},
          {"max_true_error_xy_mm", m.max_true_error_xy_mm},
          {"final_error_xy_mm", m.final_error_xy_mm},
          {"peak_speed", m.peak_speed},
          {"peak_rotation_speed", m.peak_rotation_speed},
          {"peak_accel_g", m.peak_accel_g},
          {"peak_drive_speed", m.peak_drive_speed},
          {"peak_null_projection", m.peak_null_projection},
          {"plant_healthy", m.plant_healthy}};
}

/// Refuses a move that breaks a limit anywhere along its path, with the reason.
void requireFeasible(const config::ArchiConfig& config, const trajectory::CartesianMove& move,
                     Strategy strategy) {
  const archi::ArchiDynamics dynamics(config.model);
  distribution::TwoArmLike two_arm(config.control.preload);
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  const distribution::ForceDistribution* by_strategy[] = {&two_arm, &min2, &min_inf};
  const trajectory::MoveVerdict verdict =
      trajectory::checkMove(move, dynamics, *by_strategy[static_cast<int>(strategy)]);
  if (!verdict.ok())
    throw UsageError(std::string("move refused (") +
                     std::string(distribution::strategyName(strategy)) +
                     "): " + trajectory::describe(verdict));
}

std::string strategyTitle(Strategy s) {
  switch (s) {
    case Strategy::kTwoArmLike:
      return "\"Two-arm like\" control";
    case Strategy::kMinEuclideanNorm:
      return "Minimum Euclidean norm";
    case Strategy::kMinInfinityNorm:
      return "Minimum infinity norm";
  }
  return "";
}

struct RunResult {
  Strategy strategy;
  experiment::MoveSummary summary;
};

/// Runs `move` once per strategy, handing each finished run to the outputs before the next
/// reuses its buffer; returns the summaries and the real-time factor of check + simulation.
std::vector<RunResult> runStrategies(const config::ArchiConfig& config,
                                     const trajectory::CartesianMove& move,
                                     const std::vector<Strategy>& strategies,
                                     const OutputOptions& output, double& realtime_factor) {
  // Every move is checked before any runs, so a refusal leaves no partial output behind.
  for (const Strategy s : strategies) requireFeasible(config, move, s);
  const auto [csv_dir, plots_dir] = prepareOutput(output);
  // QCustomPlot draws with Qt widgets: an offscreen application, only when figures are asked.
  std::unique_ptr<OffscreenGui> gui;
  if (!plots_dir.empty()) gui = std::make_unique<OffscreenGui>();
  bool motion_plotted = false;

  std::vector<RunResult> results;
  experiment::MoveRun run;
  double simulated = 0.0, wall = 0.0;
  for (const Strategy s : strategies) {
    const auto start = std::chrono::steady_clock::now();
    requireFeasible(config, move, s);  // timed as part of the run, as nacelle-rt will do it
    experiment::MoveExperimentSettings settings;
    settings.strategy = s;
    experiment::runArchiMove(config.model, config.control, config.plant, move, settings, run);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated += static_cast<double>(run.samples.size()) / config.control.rate;
    results.push_back({s, run.summary});
    if (!csv_dir.empty()) {
      try {
        writeMoveCsv(csv_dir / (std::string(distribution::strategyName(s)) + ".csv"), run);
      } catch (const std::runtime_error& e) {
        throw UsageError(std::string("--csv: ") + e.what());
      }
    }
    if (!plots_dir.empty()) {
      const std::string name(distribution::strategyName(s));
      try {
        // The motion is the same for every strategy (to the tracking error): plot it once.
        const bool with_motion =
            !motion_plotted &&
            (s == Strategy::kMinEuclideanNorm || strategies.size() == 1 || s == strategies.back());
        ui::writeMoveFigures(plots_dir, name, strategyTitle(s), run, with_motion);
        motion_plotted = motion_plotted || with_motion;
      } catch (const std::runtime_error& e) {
        throw UsageError(std::string("--plots: ") + e.what());
      }
    }
  }
  realtime_factor = simulated / std::max(wall, 1e-9);
  return results;
}

void printTable(const std::vector<RunResult>& results, double realtime_factor) {
  const experiment::MoveSummary* reference = nullptr;
  for (const RunResult& r : results)
    if (r.strategy == Strategy::kMinEuclideanNorm) reference = &r.summary;
  std::printf("%-9s %10s %8s %9s %9s %9s %9s %9s %9s\n", "strategy", "peak |F|", "vs min-2",
              "rms F", "err xy", "err θ", "speed", "accel", "drive v");
  std::printf("%-9s %10s %8s %9s %9s %9s %9s %9s %9s\n", "", "N", "%", "N", "mm", "deg", "m/s", "g",
              "m/s");
  for (const RunResult& r : results) {
    const experiment::MoveSummary& m = r.summary;
    char versus[16] = "ref";
    if (reference && r.strategy != Strategy::kMinEuclideanNorm)
      std::snprintf(versus, sizeof versus, "%+.1f",
                    100.0 * (m.peak_force / reference->peak_force - 1.0));
    std::printf("%-9s %10.1f %8s %9.1f %9.3f %9.3f %9.2f %9.2f %9.2f\n",
                std::string(distribution::strategyName(r.strategy)).c_str(), m.peak_force, versus,
                m.rms_force, std::max(m.max_error_x_mm, m.max_error_y_mm), m.max_error_theta_deg,
                m.peak_speed, m.peak_accel_g, m.peak_drive_speed);
  }
  trajectory::printArchiPaperPeaks(stdout);
  std::printf("simulated %.0fx faster than real time\n", realtime_factor);
}

void report(const OutputOptions& o, const std::vector<RunResult>& results, double realtime_factor,
            const trajectory::CartesianMove& move) {
  if (!o.json) {
    printTable(results, realtime_factor);
    return;
  }
  json strategies = json::object();
  for (const RunResult& r : results)
    strategies[std::string(distribution::strategyName(r.strategy))] = summaryJson(r.summary);
  std::cout << json{{"strategies", strategies},
                    {"realtime_factor", realtime_factor},
                    {"move",
                     {{"from", toJson(move.from())},
                      {"to", toJson(move.to())},
                      {"duration", move.duration()},
                      {"profile", std::string(trajectory::profileName(move.profile().kind()))}}}}
                   .dump()
            << '\n';
}

// ---- run archi-paper ------------------------------------------------------------------------

struct PaperOptions {
  RobotOptions robot;
  OutputOptions output;
};

/// The paper's experiment: 400 ms from (0.95, −0.5, π/2) to (1.35, −0.65, 0), sine/ramp.
trajectory::CartesianMove paperMove() {
  return trajectory::archiPaperMove();
}

void runPaper(const PaperOptions& o) {
  const config::ArchiConfig config = loadArchi(o.robot);
  const trajectory::CartesianMove move = paperMove();
  double rtf = 0.0;
  const auto results = runStrategies(
      config, move,
      {Strategy::kTwoArmLike, Strategy::kMinEuclideanNorm, Strategy::kMinInfinityNorm}, o.output,
      rtf);
  report(o.output, results, rtf, move);
}

// ---- run move -------------------------------------------------------------------------------

struct MoveOptions {
  RobotOptions robot;
  OutputOptions output;
  std::string from, to;
  double duration = 0.0;
  std::string profile = "sine-ramp";
  double acceleration_fraction = 1.0 / 3.0;
  std::string strategy = "all";
};

void runMove(const MoveOptions& o) {
  const config::ArchiConfig config = loadArchi(o.robot);
  const auto from = parseNumberList(o.from, 3, "--from");
  const auto to = parseNumberList(o.to, 3, "--to");
  if (!(o.duration >= 0.001) || !std::isfinite(o.duration) || o.duration > 600.0)
    throw UsageError("--duration: expected 0.001 to 600 s");
  const auto profile = trajectory::parseProfile(o.profile);
  if (!profile)
    throw UsageError("--profile: unknown profile '" + o.profile +
                     "' (sine-ramp, cycloidal, quintic)");
  if (!(o.acceleration_fraction > 0.0 && o.acceleration_fraction <= 0.5))
    throw UsageError("--accel-fraction: must be in (0, 0.5]");
  // A sine-ramp that accelerates in less than a control period is a step the controller cannot
  // follow (issue 39: 0.001 of 0.4 s asked 1 173 N of 750 N drives); the move check refuses it
  // too, but the fraction is what the user got wrong.
  const double control_period = 1.0 / config.control.rate;
  if (*profile == trajectory::ProfileKind::kSineRamp &&
      o.acceleration_fraction * o.duration < control_period) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "--accel-fraction: the acceleration phase would last %.3g ms, shorter than a "
                  "control period (%.3g ms)",
                  1e3 * o.acceleration_fraction * o.duration, 1e3 * control_period);
    throw UsageError(why);
  }
  std::vector<Strategy> strategies;
  if (o.strategy == "all") {
    strategies = {Strategy::kTwoArmLike, Strategy::kMinEuclideanNorm, Strategy::kMinInfinityNorm};
  } else if (const auto s = distribution::parseStrategy(o.strategy)) {
    strategies = {*s};
  } else {
    throw UsageError("--strategy: unknown strategy '" + o.strategy +
                     "' (two-arm, min-2, min-inf, all)");
  }
  const trajectory::CartesianMove move(
      Pose(from[0], from[1], from[2]), Pose(to[0], to[1], to[2]),
      trajectory::MotionProfile(*profile, o.duration, o.acceleration_fraction));
  double rtf = 0.0;
  const auto results = runStrategies(config, move, strategies, o.output, rtf);
  report(o.output, results, rtf, move);
}

}  // namespace

void addRunCommands(CLI::App& app) {
  CLI::App* run = app.add_subcommand("run", "Run an experiment on the simulated robot");
  run->require_subcommand(1);

  auto paper = std::make_shared<PaperOptions>();
  CLI::App* p = run->add_subcommand(
      "archi-paper", "The ARCHI paper's 400 ms move, once per force-distribution strategy");
  addRobotOptions(*p, paper->robot);
  addOutputOptions(*p, paper->output, "Write one CSV time series per strategy into DIR");
  p->callback([paper] { runPaper(*paper); });

  auto move = std::make_shared<MoveOptions>();
  CLI::App* m = run->add_subcommand("move", "Any point-to-point move of the ARCHI nacelle");
  addRobotOptions(*m, move->robot);
  addOutputOptions(*m, move->output, "Write one CSV time series per strategy into DIR");
  m->add_option("--from", move->from, "Start pose X,Y,THETA (m, m, rad)")->required();
  m->add_option("--to", move->to, "Goal pose X,Y,THETA (m, m, rad)")->required();
  m->add_option("--duration", move->duration, "Move time (s)")->required();
  m->add_option("--profile", move->profile, "sine-ramp, cycloidal or quintic")
      ->default_val("sine-ramp");
  // The default is the variable's own 1/3, shown as such: default_val(1.0 / 3.0) would print
  // 0.333333 and parse that back, and `run move` then disagreed with the study and run
  // archi-paper on the same move (119.746 N against 119.985 N).
  m->add_option("--accel-fraction", move->acceleration_fraction,
                "sine-ramp: share of the time spent accelerating (and braking), in (0, 0.5] "
                "and at least a control period")
      ->default_str("1/3");
  m->add_option("--strategy", move->strategy, "two-arm, min-2, min-inf or all")->default_val("all");
  m->callback([move] { runMove(*move); });

  addDextarRunCommands(*run);
}

}  // namespace nacelle::sim
