// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/identify_steps.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/excitation_file.hpp"
#include "common/identification_pipeline.hpp"
#include "common/machine_excitation.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_identification_run.hpp"
#include "experiment/dextar_identification_run.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"
#include "sim/robot_options.hpp"

namespace nacelle::sim {
namespace {

namespace id = identification;

struct StepOptions {
  RobotOptions robot;
  std::string out, excitation, excitation_run, validation_run, identified, recording;
  unsigned seed = 1;
  int periods = 0, validation_periods = 0;
};

[[noreturn]] void cannot(const std::string& why) {
  std::fprintf(stderr, "nacelle-sim identify: cannot identify: %s\n", why.c_str());
  throw ExitCode{3};
}

bool dextar(const StepOptions& o) {
  return o.robot.robot == "dextar";
}

std::filesystem::path configFile(const StepOptions& o) {
  return o.robot.config.empty() ? config::defaultRobotConfig(o.robot.robot)
                                : std::filesystem::path(o.robot.config);
}

identify::IdentifyRun runOf(const StepOptions& o, const std::string& command) {
  identify::IdentifyRun run;
  run.program = "nacelle-sim identify solve";
  run.command = command;
  run.seed = o.seed;
  run.date = identify::todayUtc();
  run.periods = o.periods;
  run.validation_periods = o.validation_periods;
  return run;
}

void excite(const StepOptions& o) {
  const std::filesystem::path dir = prepareDir(o.out, "--out");
  const identify::IdentifyRun run = runOf(o, "");
  try {
    std::vector<identify::ExcitationFile> files;
    if (dextar(o)) {
      const config::DextarConfig c = loadDextarRobot(o.robot);
      for (int k = 0; k < 2; ++k) {
        const id::FiveBarExcitationDesign d = identify::designFiveBar(c, run, k == 1);
        files.push_back(identify::excitationFile(d.excitation, d.condition_number));
      }
    } else {
      const config::ArchiConfig c = loadArchi(o.robot);
      for (int k = 0; k < 2; ++k) {
        const id::ArchiExcitationDesign d = identify::designArchi(c.model, run, k == 1);
        files.push_back(identify::excitationFile(d.excitation, d.condition_number));
      }
    }
    const char* names[2] = {"excitation.json", "validation.json"};
    for (int k = 0; k < 2; ++k) {
      identify::writeExcitationFile(dir / names[k], files[static_cast<std::size_t>(k)]);
      std::printf("%s: %d period%s of %g s, %ld harmonics, condition number %.1f\n",
                  (dir / names[k]).c_str(), files[static_cast<std::size_t>(k)].periods,
                  files[static_cast<std::size_t>(k)].periods == 1 ? "" : "s",
                  files[static_cast<std::size_t>(k)].period,
                  static_cast<long>(files[static_cast<std::size_t>(k)].a.cols()),
                  files[static_cast<std::size_t>(k)].condition_number);
    }
  } catch (const identify::CannotIdentify& e) {
    cannot(e.what());
  } catch (const identify::BadExcitationFile& e) {
    throw UsageError(e.what());
  }
}

/// The recording as a machine's telemetry would show it: a cycle a control period.
std::vector<identify::ExcitationSample> samplesOf(const std::vector<double>& time, double period,
                                                  int periods, int drives, int mode,
                                                  const auto& position, const auto& command) {
  std::vector<identify::ExcitationSample> out(time.size());
  for (std::size_t n = 0; n < time.size(); ++n) {
    identify::ExcitationSample& s = out[n];
    s.cycle = n;
    s.time = time[n];
    for (int i = 0; i < drives; ++i) {
      s.q[i] = position[n][i];
      s.applied[i] = command[n][i];
    }
    s.excitation_period = static_cast<std::uint32_t>(
        std::min(periods, static_cast<int>(std::floor(time[n] / period)) + 1));
    s.assembly_mode = mode;
  }
  return out;
}

void runOnPlant(const StepOptions& o) {
  identify::ExcitationFile file;
  try {
    file = identify::readExcitationFile(o.excitation, o.robot.robot);
  } catch (const identify::BadExcitationFile& e) {
    throw UsageError(std::string("--excitation: ") + e.what());
  }
  std::vector<identify::ExcitationSample> samples;
  if (dextar(o)) {
    const config::DextarConfig c = loadDextarRobot(o.robot);
    const experiment::DextarIdentificationRun run = experiment::runDextarExcitation(
        c.model, c.control, c.plant, identify::fiveBarExcitation(file));
    if (!run.plant_healthy) cannot("the plant failed during the run");
    if (!run.mode_kept) cannot("the run changed the assembly mode");
    const id::FiveBarRecording& r = run.recording;
    samples =
        samplesOf(r.time, file.period, file.periods, 2, r.assembly_mode, r.position, r.torque);
  } else {
    const config::ArchiConfig c = loadArchi(o.robot);
    const experiment::ArchiIdentificationRun run =
        experiment::runArchiExcitation(c.model, c.control, c.plant, identify::archiExcitation(file),
                                       distribution::Strategy::kMinInfinityNorm);
    if (!run.plant_healthy) cannot("the plant failed during the run");
    const id::ArchiRecording& r = run.recording;
    samples = samplesOf(r.time, file.period, file.periods, 4, 0, r.position, r.force);
  }
  if (!identify::saveRecordingCsv(o.out, samples, dextar(o) ? 2 : 4))
    throw UsageError("--out: cannot write " + o.out);
  std::printf("%s: %zu samples (%.1f s)\n", o.out.c_str(), samples.size(),
              file.period * file.periods);
}

std::vector<identify::ExcitationSample> readRecording(const std::string& file, const StepOptions& o,
                                                      const char* option) {
  std::string why;
  std::vector<identify::ExcitationSample> samples =
      identify::readRecordingCsv(file, dextar(o) ? 2 : 4, why);
  if (samples.empty()) throw UsageError(std::string(option) + ": " + why);
  return samples;
}

void solve(const StepOptions& o) {
  const std::vector<identify::ExcitationSample> excitation =
      readRecording(o.excitation_run, o, "--excitation-run");
  const std::vector<identify::ExcitationSample> validation =
      readRecording(o.validation_run, o, "--validation-run");
  const std::filesystem::path dir = prepareDir(o.out, "--out");
  const identify::IdentifyRun run =
      runOf(o, "nacelle-sim identify solve --excitation-run " + o.excitation_run);
  try {
    for (const auto* r : {&excitation, &validation})
      if (const std::string gap = identify::recordingGap(*r, "the run"); !gap.empty()) cannot(gap);
    identify::Solved solved;
    if (dextar(o)) {
      const config::DextarConfig c = loadDextarRobot(o.robot);
      const double period = 1.0 / c.control.rate;
      solved = identify::solveFiveBar(c, identify::fiveBarRecording(excitation, period),
                                      identify::fiveBarRecording(validation, period));
      identify::writeFiveBarFiles(solved, c, configFile(o), dir / "identified.yaml",
                                  dir / "report.json", run, run.command);
    } else {
      const config::ArchiConfig c = loadArchi(o.robot);
      const double period = 1.0 / c.control.rate;
      solved = identify::solveArchi(c, identify::archiRecording(excitation, period),
                                    identify::archiRecording(validation, period));
      identify::writeArchiFiles(solved, c, configFile(o), dir / "identified.yaml",
                                dir / "report.json", run, run.command);
    }
    std::printf("condition number %.1f, %d equations fitted\n%s", solved.condition_number,
                solved.equations, solved.table.c_str());
    std::printf("validation: RMS error of the predicted %s %.2f %% (nominal model %.2f %%)\n",
                dextar(o) ? "torques" : "forces", solved.validation_error, solved.nominal_error);
    std::printf("wrote %s and %s\n", (dir / "identified.yaml").c_str(),
                (dir / "report.json").c_str());
  } catch (const identify::CannotIdentify& e) {
    cannot(e.what());
  }
}

void validate(const StepOptions& o) {
  const std::vector<identify::ExcitationSample> recording =
      readRecording(o.recording, o, "--recording");
  if (const std::string gap = identify::recordingGap(recording, "the run"); !gap.empty())
    cannot(gap);
  RobotOptions identified = o.robot;
  identified.config = o.identified;
  double error = 0.0, nominal = 0.0;
  if (dextar(o)) {
    const config::DextarConfig model = loadDextarRobot(identified);
    const config::DextarConfig reference = loadDextarRobot(o.robot);
    const id::FiveBarRegression r = id::fiveBarRegression(
        model.model, identify::fiveBarRecording(recording, 1.0 / model.control.rate));
    if (!r.problem.empty()) cannot("the recording was refused: " + r.problem);
    error = id::predictionErrorPercent(r, id::fiveBarParameters(model.control));
    nominal = id::predictionErrorPercent(r, id::fiveBarParameters(reference.control));
  } else {
    const config::ArchiConfig model = loadArchi(identified);
    const config::ArchiConfig reference = loadArchi(o.robot);
    const id::ArchiRegression r = id::archiRegression(
        model.model, identify::archiRecording(recording, 1.0 / model.control.rate));
    if (!r.problem.empty()) cannot("the recording was refused: " + r.problem);
    error = id::predictionErrorPercent(r, id::lumpedParameters(model.model).vector());
    nominal = id::predictionErrorPercent(r, id::lumpedParameters(reference.model).vector());
  }
  std::printf("RMS error of the predicted %s on %s: %.2f %% with %s, %.2f %% with %s\n",
              dextar(o) ? "torques" : "forces", o.recording.c_str(), error, o.identified.c_str(),
              nominal, configFile(o).c_str());
}

}  // namespace

void addIdentifySteps(CLI::App& identify) {
  auto o = std::make_shared<StepOptions>();
  CLI::App* e = identify.add_subcommand(
      "excite",
      "Design the excitation and the validation run: DIR/excitation.json and "
      "DIR/validation.json (nothing runs)");
  addRobotOptions(*e, o->robot);
  e->add_option("--out", o->out, "Folder for the two files")->required();
  e->add_option("--seed", o->seed, "Seed of the design")->default_val(1u);
  e->add_option("--periods", o->periods, "Periods of the excitation (default: the design's)")
      ->check(CLI::Range(1, 100));
  e->add_option("--validation-periods", o->validation_periods,
                "Periods of the validation run (default: the design's)")
      ->check(CLI::Range(1, 100));
  e->callback([o] { excite(*o); });

  CLI::App* r = identify.add_subcommand(
      "run",
      "Run an excitation file on the simulated plant (the config's simulation:) and record "
      "it as a machine does (the CSV nacelle-ctl identify writes)");
  addRobotOptions(*r, o->robot);
  r->add_option("--excitation", o->excitation, "excitation.json or validation.json")->required();
  r->add_option("--out", o->out, "The recording (CSV)")->required();
  r->callback([o] { runOnPlant(*o); });

  CLI::App* s = identify.add_subcommand(
      "solve",
      "Identify from two recordings (this program's or nacelle-ctl identify's): "
      "DIR/identified.yaml and DIR/report.json");
  addRobotOptions(*s, o->robot);
  s->add_option("--excitation-run", o->excitation_run, "The excitation's recording (CSV)")
      ->required();
  s->add_option("--validation-run", o->validation_run,
                "The validation run's recording (CSV), which the fit never sees")
      ->required();
  s->add_option("--out", o->out, "Folder for identified.yaml and report.json")->required();
  s->callback([o] { solve(*o); });

  CLI::App* v = identify.add_subcommand(
      "validate",
      "The RMS error of an identified config's predicted forces on a recording, "
      "beside the --config's (the nominal)");
  addRobotOptions(*v, o->robot);
  v->add_option("--identified", o->identified, "The identified robot config")->required();
  v->add_option("--recording", o->recording, "A recording (CSV) the fit did not use")->required();
  v->callback([o] { validate(*o); });
}

}  // namespace nacelle::sim
