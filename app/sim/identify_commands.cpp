// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/identify_commands.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

#include "calibration/archi_calibration_poses.hpp"
#include "calibration/archi_self_calibration.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_calibration_run.hpp"
#include "experiment/archi_identification_run.hpp"
#include "identification/archi_excitation.hpp"
#include "identification/archi_identification.hpp"
#include "sim/dextar_identify.hpp"
#include "sim/identification_output.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"
#include "sim/robot_options.hpp"

namespace nacelle::sim {
namespace {

namespace id = identification;

struct IdentifyOptions {
  RobotOptions robot;
  std::string out;
  unsigned seed = 1;
};

/// The designed excitation's condition number a run must reach (issue 35).
constexpr double kMaxConditionNumber = 100.0;

[[noreturn]] void cannotIdentify(const std::string& why) {
  std::fprintf(stderr, "nacelle-sim identify: cannot identify: %s\n", why.c_str());
  throw ExitCode{3};
}

std::string today() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &utc);
  return text;
}

/// The excitation run on the simulated plant through the real controller, or exit 3.
id::ArchiRecording record(const config::ArchiConfig& c, const id::ArchiExcitation& e,
                          const char* what) {
  // The minimum-infinity-norm strategy changes the internal force all along the run, which the
  // projection must leave out.
  const experiment::ArchiIdentificationRun run = experiment::runArchiExcitation(
      c.model, c.control, c.plant, e, distribution::Strategy::kMinInfinityNorm);
  if (!run.plant_healthy) cannotIdentify(std::string("the plant failed during the ") + what);
  return run.recording;
}

struct CalibratedOffsets {
  bool solved = false;
  archi::DriveVector value = archi::DriveVector::Zero();  ///< m, zero mean
  std::string reason;
};

/// The simulated robot's drive offsets by self-calibration on virtual time. Zero mean: the
/// common offset is a translation along the rail, which the dynamics do not see either.
CalibratedOffsets calibrateOffsets(const config::ArchiConfig& c) {
  const calibration::CalibrationPoseSet set = calibration::designCalibrationPoses(c.model);
  const experiment::CalibrationRecording run =
      experiment::recordArchiCalibration(c.model, c.control, c.plant, set.poses);
  CalibratedOffsets out;
  if (!run.plant_healthy) {
    out.reason = "the plant failed during the calibration run";
    return out;
  }
  const calibration::ArchiCalibrationResult r = calibration::calibrateArchi(c.model, run.readings);
  out.solved = r.ok();
  out.reason = r.reason;
  if (out.solved) out.value = r.offsets;
  return out;
}

id::ArchiRecording corrected(id::ArchiRecording recording, const CalibratedOffsets& offsets) {
  if (offsets.solved)
    for (archi::DriveVector& q : recording.position) q -= offsets.value;
  return recording;
}

void runIdentify(const IdentifyOptions& o) {
  if (o.robot.robot == "dextar") {
    runDextarIdentify(o.robot, prepareDir(o.out, "--out"), o.seed, today());
    return;
  }
  const config::ArchiConfig c = loadArchi(o.robot);
  const std::filesystem::path config_file = o.robot.config.empty()
                                                ? config::defaultRobotConfig("archi")
                                                : std::filesystem::path(o.robot.config);
  const std::filesystem::path dir = prepareDir(o.out, "--out");

  // Designed and checked before anything moves.
  const id::ArchiExcitationOptions excitation_options;
  const id::ArchiExcitationDesign design =
      id::designArchiExcitation(c.model, excitation_options, o.seed);
  if (!design.feasible) cannotIdentify("no excitation within the limits: " + design.problem);
  if (!(design.condition_number <= kMaxConditionNumber))
    cannotIdentify("the best excitation's condition number is " +
                   std::to_string(design.condition_number) + ", above " +
                   std::to_string(kMaxConditionNumber));

  // The drive offsets first, from the fourth encoder (self-calibration, slow moves through
  // designed poses): the identification's kinematics then read the drives as they are.
  const CalibratedOffsets offsets = calibrateOffsets(c);
  const id::ArchiIdentification result =
      id::identifyArchi(c.model, corrected(record(c, design.excitation, "excitation"), offsets));
  if (result.outcome == id::ArchiIdentificationOutcome::kBadRecording)
    cannotIdentify("the recording was refused: " + result.problem);
  if (result.outcome != id::ArchiIdentificationOutcome::kIdentified) {
    std::string unseen;
    for (int p = 0; p < id::kArchiParameterCount; ++p)
      if (!result.solution.base[static_cast<std::size_t>(p)])
        unseen += (unseen.empty() ? "" : ", ") + id::parameterName(p);
    cannotIdentify("the run's condition number is " +
                   std::to_string(result.solution.condition_number) +
                   " and it cannot tell apart: " + unseen);
  }
  const std::vector<IdentifiedKey> keys = archiConfigKeys(c.model, result);
  const std::vector<std::string> wrong = unphysical(keys);
  if (!wrong.empty()) {
    std::string list;
    for (const std::string& w : wrong) list += (list.empty() ? "" : ", ") + w;
    cannotIdentify("identified values without physical sense (not written): " + list);
  }

  // Validation on a run the fit never saw: another seed, another period.
  id::ArchiExcitationOptions validation_options;
  validation_options.period = 3.7;
  validation_options.periods = 2;
  validation_options.starts = 2;
  validation_options.evaluations = 150;
  const id::ArchiExcitationDesign validation =
      id::designArchiExcitation(c.model, validation_options, o.seed + 7919u);
  if (!validation.feasible)
    cannotIdentify("no validation run within the limits: " + validation.problem);
  const id::ArchiRegression check = id::archiRegression(
      c.model, corrected(record(c, validation.excitation, "validation run"), offsets));
  if (!check.problem.empty()) cannotIdentify("the validation run was refused: " + check.problem);
  const double error = id::predictionErrorPercent(check, result.identified.vector());
  const double nominal_error = id::predictionErrorPercent(check, result.nominal.vector());

  char run[96];
  std::snprintf(run, sizeof run, "nacelle-sim identify --seed %u, %d periods of %g s", o.seed,
                design.excitation.periods, design.excitation.period);
  writeIdentifiedConfig(config_file, dir / "identified.yaml", keys,
                        plant::plantTruth(c.model, c.plant), today(), run);
  writeReport(dir / "report.json", result.solution.condition_number, keys, error,
              offsets.solved ? std::vector<double>(offsets.value.data(), offsets.value.data() + 4)
                             : std::vector<double>{});
  if (offsets.solved)
    std::printf(
        "drive offsets (self-calibration, zero mean, mm): %+.4f %+.4f %+.4f %+.4f, "
        "taken off the readings\n",
        1e3 * offsets.value[0], 1e3 * offsets.value[1], 1e3 * offsets.value[2],
        1e3 * offsets.value[3]);
  else
    std::printf("drive offsets: not found (%s); the readings are used as they are\n",
                offsets.reason.c_str());
  std::printf("excitation: condition number %.1f (designed %.1f), %d samples fitted\n",
              result.solution.condition_number, design.condition_number, result.samples);
  for (int p = 0; p < id::kArchiParameterCount; ++p)
    std::printf("  %-20s nominal %10.4f  identified %10.4f  %%sigma %6.2f\n",
                id::parameterName(p).c_str(), result.nominal.vector()[p],
                result.identified.vector()[p], result.solution.sigma_percent[p]);
  std::printf("validation: RMS error of the predicted forces %.2f %% (nominal model %.2f %%)\n",
              error, nominal_error);
  std::printf("wrote %s and %s\n", (dir / "identified.yaml").c_str(),
              (dir / "report.json").c_str());
}

}  // namespace

void addIdentifyCommands(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* c = app.add_subcommand(
      "identify",
      "Identify the robot's dynamic parameters (ARCHI, or --robot dextar): design an excitation, "
      "run it and a validation run on the simulated plant, write DIR/identified.yaml and "
      "DIR/report.json");
  addRobotOptions(*c, o->robot);
  c->add_option("--out", o->out, "Folder for identified.yaml and report.json")->required();
  c->add_option("--seed", o->seed, "Seed of the excitation's design (the same seed, the same run)")
      ->default_val(1u);
  c->callback([o] { runIdentify(*o); });
}

}  // namespace nacelle::sim
