// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/archi_program_commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/program_report.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "plots/program_figures.hpp"
#include "program/program_preview.hpp"
#include "sim/move_csv.hpp"
#include "sim/number_list.hpp"
#include "sim/program_output.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::sim {
namespace {

using distribution::Strategy;
using nlohmann::json;
using program::StepKind;

struct Loaded {
  config::ArchiConfig config;
  program::Program program;
  archi::Pose start;
  program::PreviewOptions options;
};

Loaded load(const ProgramOptions& o) {
  Loaded l{loadArchi(o.robot), {}, trajectory::archiPaperMove().from(), {}};
  l.program = loadProgramFile(o, o.robot.robot);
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
                       const ProgramOutputDirs& dirs) {
  if (!dirs.csv.empty()) {
    const std::filesystem::path file = dirs.csv / "preview.csv";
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
  if (!dirs.plots.empty())
    renderProgramFigure([&] {
      ui::writeProgramPreviewFigure(
          dirs.plots / "program-preview.png",
          "Predicted drive forces: " + std::filesystem::path(o.file).filename().string(), p);
    });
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

}  // namespace

void checkArchiProgram(const ProgramOptions& o) {
  const Loaded l = load(o);
  const auto initial = parseStrategyOption(o.strategy, false);
  const ProgramOutputDirs dirs = prepareProgramOutput(o);
  const program::ProgramPreview p = preview(l, *initial, dirs.any());
  if (p.ok) writePreviewFiles(o, p, dirs);
  printProgramPreview(o, l.program, p);
  if (!p.ok) refuseProgram(o, p.problem);
}

void runArchiProgram(const ProgramOptions& o) {
  const Loaded l = load(o);
  // "all": each strategy drives the whole program (its strategy steps ignored); "program":
  // the program's own strategy steps, from min-2; a name: that strategy throughout.
  const std::optional<Strategy> only = parseStrategyOption(o.strategy, true);
  const bool follow = o.strategy == "program";
  const ProgramOutputDirs dirs = prepareProgramOutput(o);
  const program::ProgramPreview p =
      preview(l, only.value_or(Strategy::kMinEuclideanNorm), dirs.any());
  if (!p.ok) {
    if (o.json) std::cout << previewJson(l, p, nullptr).dump() << '\n';
    std::fprintf(stderr, "nacelle-sim: program refused: %s\n", p.problem.c_str());
    throw ExitCode(3);
  }
  writePreviewFiles(o, p, dirs);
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
      if (!dirs.csv.empty()) {
        const std::string name =
            "measured-" + std::string(distribution::strategyName(settings.strategy)) + "-step" +
            std::to_string(s.step) +
            (l.program.repeat > 1 ? "-pass" + std::to_string(s.pass) : "") + ".csv";
        try {
          writeMoveCsv(dirs.csv / name, run);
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

}  // namespace nacelle::sim
