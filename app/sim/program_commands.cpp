// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/program_commands.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/program_report.hpp"
#include "config/program_file.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "experiment/dextar_program_experiment.hpp"
#include "plots/program_figures.hpp"
#include "program/dextar_program_preview.hpp"
#include "program/program_preview.hpp"
#include "sim/json_output.hpp"
#include "sim/move_csv.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"
#include "sim/robot_options.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::sim {
namespace {

using distribution::Strategy;
using nlohmann::json;
using program::StepKind;

struct ProgramOptions {
  RobotOptions robot;
  std::string file;
  std::string from;               // empty: the paper's start pose
  std::string strategy = "all";   // run: who drives; check: who starts
  double preload = std::nan("");  // NaN: the config's
  double limit = 0.0;             // 0: the drives' limit
  bool json = false;
  std::string csv_dir, plots_dir;
};

struct Loaded {
  config::ArchiConfig config;
  program::Program program;
  archi::Pose start;
  program::PreviewOptions options;
};

Loaded load(const ProgramOptions& o) {
  Loaded l{loadArchi(o.robot), {}, trajectory::archiPaperMove().from(), {}};
  try {
    l.program = config::loadProgram(o.file, o.robot.robot);
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("program: ") + e.what());
  }
  if (!o.from.empty()) {
    const auto from = parseNumberList(o.from, 3, "--from");
    l.start = archi::Pose(from[0], from[1], from[2]);
  }
  l.options.preload = std::isnan(o.preload) ? l.config.control.preload : o.preload;
  if (!std::isfinite(l.options.preload) || std::abs(l.options.preload) > 300.0)
    throw UsageError("--preload: must be in [-300, 300] N");
  if (!(o.limit >= 0.0) || !std::isfinite(o.limit))
    throw UsageError("--limit: must be a force in N (0: the drives' limit)");
  l.options.force_limit = o.limit;
  return l;
}

/// What the simulated robot did over one step, per strategy that ran it.
struct Measured {
  double peak_force = 0.0, rms_force = 0.0, max_error_xy_mm = 0.0;
  bool ran = false;
};

json previewJson(const Loaded& l, const program::ProgramPreview& p,
                 const std::vector<std::array<std::optional<Measured>, 3>>* measured) {
  json j = report::previewJson(l.program, p);
  if (measured == nullptr) return j;
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    json m = json::object();
    for (const Strategy st : distribution::kAllStrategies) {
      const auto& r = (*measured)[k][static_cast<std::size_t>(st)];
      if (r && r->ran)
        m[std::string(distribution::strategyName(st))] = {{"peak_force", r->peak_force},
                                                          {"rms_force", r->rms_force},
                                                          {"max_error_xy_mm", r->max_error_xy_mm}};
    }
    j["steps"][k]["measured"] = m;
  }
  // The whole program per strategy: the largest step peak, the RMS over the moves' time
  // (dwells and strategy changes hold still, so they add no force to speak of), the largest
  // error.
  json total = json::object();
  for (const Strategy st : distribution::kAllStrategies) {
    Measured t;
    double square_time = 0.0, time = 0.0;
    for (std::size_t k = 0; k < p.steps.size(); ++k) {
      const auto& r = (*measured)[k][static_cast<std::size_t>(st)];
      if (!r || !r->ran) continue;
      t.ran = true;
      t.peak_force = std::max(t.peak_force, r->peak_force);
      t.max_error_xy_mm = std::max(t.max_error_xy_mm, r->max_error_xy_mm);
      square_time += r->rms_force * r->rms_force * p.steps[k].duration;
      time += p.steps[k].duration;
    }
    if (!t.ran) continue;
    t.rms_force = time > 0.0 ? std::sqrt(square_time / time) : 0.0;
    total[std::string(distribution::strategyName(st))] = {{"peak_force", t.peak_force},
                                                          {"rms_force", t.rms_force},
                                                          {"max_error_xy_mm", t.max_error_xy_mm}};
  }
  j["total"]["measured"] = total;
  return j;
}

/// The figures and tables the options ask for, written before anything is printed, so a
/// folder that cannot be written is an error with nothing half done.
void writePreviewFiles(const ProgramOptions& o, const program::ProgramPreview& p,
                       const std::filesystem::path& csv_dir,
                       const std::filesystem::path& plots_dir) {
  if (!csv_dir.empty()) {
    const std::filesystem::path file = csv_dir / "preview.csv";
    std::ofstream out(file);
    out << "time";
    for (const Strategy s : distribution::kAllStrategies)
      for (int i = 1; i <= 4; ++i) out << ',' << distribution::strategyName(s) << "_F" << i;
    out << '\n';
    out.precision(9);
    for (const program::PreviewSample& sample : p.samples) {
      out << sample.time;
      for (const auto& forces : sample.forces)
        for (int i = 0; i < 4; ++i) out << ',' << forces[i];
      out << '\n';
    }
    if (!out.flush()) throw UsageError("--csv: cannot write " + file.string());
  }
  if (!plots_dir.empty()) {
    const OffscreenGui gui;
    try {
      ui::writeProgramPreviewFigure(
          plots_dir / "program-preview.png",
          "Predicted drive forces: " + std::filesystem::path(o.file).filename().string(), p);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--plots: ") + e.what());
    }
  }
}

program::ProgramPreview preview(const Loaded& l, Strategy initial, bool keep_samples = false) {
  program::PreviewOptions options = l.options;
  options.initial_strategy = initial;
  options.keep_samples = keep_samples;
  const archi::ArchiDynamics dynamics(l.config.model);
  return program::previewArchiProgram(l.program, dynamics, l.start, options);
}

std::optional<Strategy> parseStrategyOption(const std::string& name, bool all_allowed) {
  if (all_allowed && (name == "all" || name == "program")) return std::nullopt;
  const auto s = distribution::parseStrategy(name);
  if (!s)
    throw UsageError("--strategy: unknown strategy '" + name + "' (two-arm, min-2, min-inf" +
                     (all_allowed ? ", program, all)" : ")"));
  return s;
}

struct DextarLoaded {
  config::DextarConfig config;
  program::Program program;
  program::DextarProgramPreview preview;
};

/// DexTAR: from --from X,Y (default P0) in assembly mode +1, with nacelle-rt's limits.
DextarLoaded previewDextar(const ProgramOptions& o) {
  DextarLoaded l{loadDextarRobot(o.robot), {}, {}};
  try {
    l.program = config::loadProgram(o.file, "dextar");
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("program: ") + e.what());
  }
  five_bar::Point start = program::kCrossingStart;
  if (!o.from.empty()) {
    const auto from = parseNumberList(o.from, 2, "--from");
    start = five_bar::Point(from[0], from[1]);
  }
  const control::FiveBarController controller(l.config.model, l.config.control);
  trajectory::FiveBarCheckLimits limits;
  limits.zone = l.config.control.alpha * l.config.control.epsilon;
  l.preview = program::previewDextarProgram(l.program, controller, start, 1, limits);
  return l;
}

void printDextarPreview(const ProgramOptions& o, const DextarLoaded& l) {
  if (o.json)
    std::cout << report::previewJson(l.program, l.preview).dump() << '\n';
  else
    report::printPreview(l.preview);
}

[[noreturn]] void refuseDextar(const ProgramOptions& o, const DextarLoaded& l) {
  printDextarPreview(o, l);
  if (!o.json)
    std::fprintf(stderr, "nacelle-sim: program refused: %s\n", l.preview.problem.c_str());
  throw ExitCode(3);
}

void checkDextarProgram(const ProgramOptions& o) {
  if (!o.csv_dir.empty() || !o.plots_dir.empty())
    throw UsageError(
        "--csv/--plots: a DexTAR preview has no time series (run program writes them)");
  const DextarLoaded l = previewDextar(o);
  if (!l.preview.ok) refuseDextar(o, l);
  printDextarPreview(o, l);
}

json dextarMeasuredJson(const experiment::DextarStepMeasured& m) {
  return {{"peak_torque", m.peak_torque},
          {"peak_motor", m.peak_motor + 1},
          {"max_joint_error_deg", m.max_joint_error_deg},
          {"max_position_error_mm", m.max_position_error_mm},
          {"saturated_ms", m.saturated_ms},
          {"assembly_mode_changes", m.assembly_mode_changes}};
}

/// Every cycle of a DexTAR program run: what the controller asked and where the platform was.
void writeDextarRunCsv(const std::filesystem::path& file, const experiment::DextarProgramRun& run) {
  std::ofstream out(file);
  out << "time,step,pass,x_desired,y_desired,x,y,x_estimate,y_estimate,torque1,torque2,applied1,"
         "applied2,error_q1_deg,error_q2_deg,delta\n";
  out.precision(9);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (const experiment::DextarProgramSample& s : run.samples)
    out << s.time << ',' << s.step << ',' << s.pass << ',' << s.desired.x() << ',' << s.desired.y()
        << ',' << s.actual.x() << ',' << s.actual.y() << ',' << s.estimate.x() << ','
        << s.estimate.y() << ',' << s.torque[0] << ',' << s.torque[1] << ',' << s.applied[0] << ','
        << s.applied[1] << ',' << kDeg * s.error[0] << ',' << kDeg * s.error[1] << ',' << s.delta
        << '\n';
  if (!out.flush()) throw UsageError("--csv: cannot write " + file.string());
}

/// The DexTAR program on the simulated five-bar (the configuration's loop), measured beside
/// the preview's prediction; exit 1, with what was measured, if it did not complete.
void runDextarProgram(const ProgramOptions& o) {
  if (o.strategy != "all")
    throw UsageError("--strategy: DexTAR has no force distribution strategies");
  const auto csv_dir = o.csv_dir.empty() ? std::filesystem::path() : prepareDir(o.csv_dir, "--csv");
  const auto plots_dir =
      o.plots_dir.empty() ? std::filesystem::path() : prepareDir(o.plots_dir, "--plots");
  const DextarLoaded l = previewDextar(o);
  if (!l.preview.ok) refuseDextar(o, l);
  const experiment::DextarProgramRun run =
      experiment::runDextarProgram(l.config.model, l.config.control, l.config.plant, l.program,
                                   l.preview, !csv_dir.empty() || !plots_dir.empty());
  if (!csv_dir.empty()) writeDextarRunCsv(csv_dir / "dextar-program.csv", run);
  if (!plots_dir.empty()) {
    const OffscreenGui gui;
    try {
      ui::writeDextarProgramFigure(plots_dir / "dextar-program-torques.png",
                                   "DexTAR program on the simulated robot: " +
                                       std::filesystem::path(o.file).filename().string(),
                                   run, l.preview);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--plots: ") + e.what());
    }
  }
  json j = report::previewJson(l.program, l.preview);
  for (std::size_t k = 0; k < run.steps.size() && k < j["steps"].size(); ++k)
    if (run.steps[k].ran) j["steps"][k]["measured"] = dextarMeasuredJson(run.steps[k]);
  j["total"]["measured"] = dextarMeasuredJson(run.total);
  j["completed"] = run.completed;
  if (!run.completed) j["problem"] = run.problem;
  j["loop"] = {{"compliant", l.config.compliant_loop},
               {"stiffness", l.config.compliant_loop ? json(l.config.loop_stiffness) : json()}};
  if (o.json) {
    std::cout << j.dump() << '\n';
  } else {
    report::printPreview(l.preview);
    std::printf(
        "\nmeasured on the simulated robot (%s): peak torque asked (N*m), max joint error (deg), "
        "max platform error (mm), saturated (ms)\n",
        l.config.compliant_loop ? "compliant loop" : "rigid links");
    const auto line = [](const char* label, const experiment::DextarStepMeasured& m,
                         bool crossing) {
      std::printf("%-8s %7.3f (motor %d) %8.3f %9.3f %6.0f%s\n", label, m.peak_torque,
                  m.peak_motor + 1, m.max_joint_error_deg, m.max_position_error_mm, m.saturated_ms,
                  crossing
                      ? (m.assembly_mode_changes == 2 ? "  crossed and back" : "  DID NOT CROSS")
                      : "");
    };
    for (const experiment::DextarStepMeasured& m : run.steps) {
      char label[24];
      std::snprintf(label, sizeof label, "step %d", m.step);
      line(label, m, m.kind == StepKind::kCrossing);
    }
    line("total", run.total, false);
  }
  if (!run.completed) {
    std::fprintf(stderr, "nacelle-sim: the program did not complete: %s\n", run.problem.c_str());
    throw ExitCode(1);
  }
}

void checkProgram(const ProgramOptions& o) {
  if (o.robot.robot == "dextar") return checkDextarProgram(o);
  const Loaded l = load(o);
  const auto initial = parseStrategyOption(o.strategy, false);
  const auto csv_dir = o.csv_dir.empty() ? std::filesystem::path() : prepareDir(o.csv_dir, "--csv");
  const auto plots_dir =
      o.plots_dir.empty() ? std::filesystem::path() : prepareDir(o.plots_dir, "--plots");
  const program::ProgramPreview p = preview(l, *initial, !csv_dir.empty() || !plots_dir.empty());
  if (p.ok) writePreviewFiles(o, p, csv_dir, plots_dir);
  if (o.json)
    std::cout << previewJson(l, p, nullptr).dump() << '\n';
  else
    report::printPreview(p);
  if (!p.ok) {
    if (!o.json) std::fprintf(stderr, "nacelle-sim: program refused: %s\n", p.problem.c_str());
    throw ExitCode(3);
  }
}

void runProgram(const ProgramOptions& o) {
  if (o.robot.robot == "dextar") return runDextarProgram(o);
  const Loaded l = load(o);
  // "all": each strategy drives the whole program (its strategy steps ignored); "program":
  // the program's own strategy steps, from min-2; a name: that strategy throughout.
  const std::optional<Strategy> only = parseStrategyOption(o.strategy, true);
  const bool follow = o.strategy == "program";
  const auto csv_dir = o.csv_dir.empty() ? std::filesystem::path() : prepareDir(o.csv_dir, "--csv");
  const auto plots_dir =
      o.plots_dir.empty() ? std::filesystem::path() : prepareDir(o.plots_dir, "--plots");
  const program::ProgramPreview p = preview(l, only.value_or(Strategy::kMinEuclideanNorm),
                                            !csv_dir.empty() || !plots_dir.empty());
  if (!p.ok) {
    if (o.json) std::cout << previewJson(l, p, nullptr).dump() << '\n';
    std::fprintf(stderr, "nacelle-sim: program refused: %s\n", p.problem.c_str());
    throw ExitCode(3);
  }
  writePreviewFiles(o, p, csv_dir, plots_dir);
  std::vector<Strategy> drivers;
  if (follow || only)
    drivers = {only.value_or(Strategy::kMinEuclideanNorm)};
  else
    drivers.assign(std::begin(distribution::kAllStrategies),
                   std::end(distribution::kAllStrategies));
  std::vector<std::array<std::optional<Measured>, 3>> measured(p.steps.size());
  experiment::MoveRun run;
  for (const Strategy driver : drivers) {
    for (std::size_t k = 0; k < p.steps.size(); ++k) {
      const program::StepPreview& s = p.steps[k];
      if (s.kind != StepKind::kMove) continue;
      const program::Step& step = l.program.steps[static_cast<std::size_t>(s.step - 1)];
      experiment::MoveExperimentSettings settings;
      settings.strategy = follow ? s.runs_with : driver;
      settings.settle_time = 0.0;  // the next step starts where this one ends
      const trajectory::CartesianMove move(s.from, step.pose,
                                           trajectory::MotionProfile(step.profile, step.duration));
      experiment::runArchiMove(l.config.model, l.config.control, l.config.plant, move, settings,
                               run);
      Measured m;
      m.ran = true;
      m.peak_force = run.summary.peak_force;
      m.rms_force = run.summary.rms_force;
      for (const experiment::MoveSample& sample : run.samples)
        m.max_error_xy_mm = std::max(m.max_error_xy_mm, 1e3 * sample.error.head<2>().norm());
      measured[k][static_cast<std::size_t>(settings.strategy)] = m;
      if (!csv_dir.empty()) {
        const std::string name =
            "measured-" + std::string(distribution::strategyName(settings.strategy)) + "-step" +
            std::to_string(s.step) +
            (l.program.repeat > 1 ? "-pass" + std::to_string(s.pass) : "") + ".csv";
        try {
          writeMoveCsv(csv_dir / name, run);
        } catch (const std::runtime_error& e) {
          throw UsageError(std::string("--csv: ") + e.what());
        }
      }
    }
  }
  if (o.json) {
    std::cout << previewJson(l, p, &measured).dump() << '\n';
    return;
  }
  report::printPreview(p);
  std::printf("\nmeasured on the simulated robot, peak / rms (N), max xy error (mm):\n");
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    if (p.steps[k].kind != StepKind::kMove) continue;
    std::printf("step %-3d", p.steps[k].step);
    for (const Strategy st : distribution::kAllStrategies) {
      const auto& m = measured[k][static_cast<std::size_t>(st)];
      char cell[48] = "-";
      if (m)
        std::snprintf(cell, sizeof cell, "%.1f / %.1f, %.3f", m->peak_force, m->rms_force,
                      m->max_error_xy_mm);
      std::printf("   %-8s %-24s", std::string(distribution::strategyName(st)).c_str(), cell);
    }
    std::printf("\n");
  }
}

void addOptions(CLI::App& c, ProgramOptions& o, const char* strategy_help,
                const char* strategy_default) {
  addRobotOptions(c, o.robot);
  c.add_option("file", o.file, "The program (YAML, format: nacelle-program)")->required();
  c.add_option("--from", o.from,
               "Start pose X,Y,THETA (default the paper's start); DexTAR X,Y (default P0)");
  c.add_option("--strategy", o.strategy, strategy_help)->default_val(strategy_default);
  c.add_option("--preload", o.preload, "Two-arm preload (N; default the config's)");
  c.add_option("--limit", o.limit, "The force limit to report against (N; default the drives')");
  c.add_flag("--json", o.json, "Print one JSON object");
  c.add_option("--csv", o.csv_dir,
               "Write preview.csv (every strategy's predicted forces) and, when run, one CSV per "
               "measured move into DIR");
  c.add_option("--plots", o.plots_dir, "Render program-preview.png into DIR");
}

}  // namespace

void addProgramCommands(CLI::App& app) {
  CLI::App& check = *app.add_subcommand("check", "Check without running anything");
  check.require_subcommand(1);
  CLI::App& run = *app.get_subcommand("run");
  auto checked = std::make_shared<ProgramOptions>();
  CLI::App* c = check.add_subcommand(
      "program",
      "Check a trajectory program along its whole path and preview every strategy's "
      "drive forces (nothing moves); exit 3 when refused");
  addOptions(*c, *checked, "The strategy in use at the start: two-arm, min-2, min-inf", "min-2");
  c->callback([checked] { checkProgram(*checked); });

  auto ran = std::make_shared<ProgramOptions>();
  CLI::App* r = run.add_subcommand(
      "program", "Run a trajectory program on the simulated robot: measured beside predicted");
  addOptions(*r, *ran,
             "Who drives: all (each strategy the whole program), program (its own strategy "
             "steps), or one strategy",
             "all");
  r->callback([ran] { runProgram(*ran); });
}

}  // namespace nacelle::sim
