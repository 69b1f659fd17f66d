// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/dextar_program_commands.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/program_report.hpp"
#include "experiment/dextar_program_experiment.hpp"
#include "plots/program_figures.hpp"
#include "program/dextar_program_preview.hpp"
#include "sim/number_list.hpp"
#include "sim/program_output.hpp"
#include "units/angles.hpp"

namespace nacelle::sim {
namespace {

using nlohmann::json;
using program::StepKind;

struct DextarLoaded {
  config::DextarConfig config;
  program::Program program;
  program::DextarProgramPreview preview;
};

/// DexTAR: from --from X,Y (default P0) in assembly mode +1, with nacelle-rt's limits.
DextarLoaded previewDextar(const ProgramOptions& o) {
  DextarLoaded l{loadDextarRobot(o.robot), {}, {}};
  l.program = loadProgramFile(o, "dextar");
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

[[noreturn]] void refuseDextar(const ProgramOptions& o, const DextarLoaded& l) {
  printProgramPreview(o, l.program, l.preview);
  refuseProgram(o, l.preview.problem);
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
  for (const experiment::DextarProgramSample& s : run.samples)
    out << s.time << ',' << s.step << ',' << s.pass << ',' << s.desired.x() << ',' << s.desired.y()
        << ',' << s.actual.x() << ',' << s.actual.y() << ',' << s.estimate.x() << ','
        << s.estimate.y() << ',' << s.torque[0] << ',' << s.torque[1] << ',' << s.applied[0] << ','
        << s.applied[1] << ',' << units::degrees(s.error[0]) << ',' << units::degrees(s.error[1])
        << ',' << s.delta << '\n';
  if (!out.flush()) throw UsageError("--csv: cannot write " + file.string());
}

}  // namespace

void checkDextarProgram(const ProgramOptions& o) {
  if (!o.csv_dir.empty() || !o.plots_dir.empty())
    throw UsageError(
        "--csv/--plots: a DexTAR preview has no time series (run program writes them)");
  const DextarLoaded l = previewDextar(o);
  if (!l.preview.ok) refuseDextar(o, l);
  printProgramPreview(o, l.program, l.preview);
}

/// The DexTAR program on the simulated five-bar (the configuration's loop), measured beside
/// the preview's prediction; exit 1, with what was measured, if it did not complete.
void runDextarProgram(const ProgramOptions& o) {
  if (o.strategy != "all")
    throw UsageError("--strategy: DexTAR has no force distribution strategies");
  const ProgramOutputDirs dirs = prepareProgramOutput(o);
  const DextarLoaded l = previewDextar(o);
  if (!l.preview.ok) refuseDextar(o, l);
  const experiment::DextarProgramRun run = experiment::runDextarProgram(
      l.config.model, l.config.control, l.config.plant, l.program, l.preview, dirs.any());
  if (!dirs.csv.empty()) writeDextarRunCsv(dirs.csv / "dextar-program.csv", run);
  if (!dirs.plots.empty())
    renderProgramFigure([&] {
      ui::writeDextarProgramFigure(dirs.plots / "dextar-program-torques.png",
                                   "DexTAR program on the simulated robot: " +
                                       std::filesystem::path(o.file).filename().string(),
                                   run, l.preview);
    });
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

}  // namespace nacelle::sim
