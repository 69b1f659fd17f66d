// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/identify_commands.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "calibration/archi_calibration_poses.hpp"
#include "calibration/archi_self_calibration.hpp"
#include "common/identification_pipeline.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_calibration_run.hpp"
#include "experiment/archi_identification_run.hpp"
#include "sim/dextar_identify.hpp"
#include "sim/identify_steps.hpp"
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

[[noreturn]] void cannotIdentify(const std::string& why) {
  std::fprintf(stderr, "nacelle-sim identify: cannot identify: %s\n", why.c_str());
  throw ExitCode{3};
}

/// The excitation run on the simulated plant through the real controller, or exit 3.
id::ArchiRecording record(const config::ArchiConfig& c, const id::ArchiExcitation& e,
                          const char* what) {
  // The minimum-infinity-norm strategy changes the internal force all along the run, which the
  // projection must leave out.
  const experiment::ArchiIdentificationRun run = experiment::runArchiExcitation(
      c.model, c.control, c.plant, e, distribution::Strategy::kMinInfinityNorm);
  if (!run.plant_healthy)
    throw identify::CannotIdentify(std::string("the plant failed during the ") + what);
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
  identify::IdentifyRun run;
  run.program = "nacelle-sim identify";
  run.seed = o.seed;
  run.date = identify::todayUtc();
  try {
    if (o.robot.robot == "dextar") {
      runDextarIdentify(o.robot, prepareDir(o.out, "--out"), run);
      return;
    }
    const config::ArchiConfig c = loadArchi(o.robot);
    const std::filesystem::path config_file = o.robot.config.empty()
                                                  ? config::defaultRobotConfig("archi")
                                                  : std::filesystem::path(o.robot.config);
    const std::filesystem::path dir = prepareDir(o.out, "--out");
    run.command = "nacelle-sim identify --seed " + std::to_string(o.seed);
    // The drive offsets first, from the fourth encoder (self-calibration, slow moves through
    // designed poses): the identification's kinematics then read the drives as they are.
    const CalibratedOffsets offsets = calibrateOffsets(c);
    if (offsets.solved)
      std::printf(
          "drive offsets (self-calibration, zero mean, mm): %+.4f %+.4f %+.4f %+.4f, "
          "taken off the readings\n",
          1e3 * offsets.value[0], 1e3 * offsets.value[1], 1e3 * offsets.value[2],
          1e3 * offsets.value[3]);
    else
      std::printf("drive offsets: not found (%s); the readings are used as they are\n",
                  offsets.reason.c_str());
    identify::identifyArchiRobot(
        c, config_file, dir, run,
        [&](const id::ArchiExcitation& e, const char* what) {
          return corrected(record(c, e, what), offsets);
        },
        offsets.solved ? std::vector<double>(offsets.value.data(), offsets.value.data() + 4)
                       : std::vector<double>{});
  } catch (const identify::CannotIdentify& e) {
    cannotIdentify(e.what());
  }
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
  c->add_option("--out", o->out,
                "Folder for identified.yaml and report.json (required without a step)");
  c->add_option("--seed", o->seed, "Seed of the excitation's design (the same seed, the same run)")
      ->default_val(1u);
  // The whole identification, or one of its steps (identify_steps.hpp).
  addIdentifySteps(*c);
  c->require_subcommand(0, 1);
  c->callback([o, c] {
    if (!c->get_subcommands().empty()) return;
    if (o->out.empty()) throw UsageError("identify: --out DIR is required");
    runIdentify(*o);
  });
}

}  // namespace nacelle::sim
