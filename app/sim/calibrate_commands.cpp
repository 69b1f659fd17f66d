// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/calibrate_commands.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "calibration/archi_calibration_poses.hpp"
#include "calibration/archi_self_calibration.hpp"
#include "experiment/archi_calibration_run.hpp"
#include "sim/json_output.hpp"
#include "sim/number_list.hpp"
#include "sim/robot_options.hpp"

namespace nacelle::sim {
namespace {

using calibration::ArchiCalibrationResult;
using nlohmann::json;

struct CalibrateOptions {
  RobotOptions robot;
  int poses = 30;
  unsigned seed = 1;
  bool geometry = false;
  int reference_drive = 0;  // 1–4, 0: zero mean
  std::string offsets;      // overrides simulation.drive_offsets (m)
  double noise = -1.0;      // overrides simulation.position_noise (m rms) when ≥ 0
  bool json = false;
};

const char* statusName(calibration::CalibrationStatus s) {
  switch (s) {
    case calibration::CalibrationStatus::kSolved:
      return "solved";
    case calibration::CalibrationStatus::kTooFewReadings:
      return "too_few_readings";
    case calibration::CalibrationStatus::kNotFinite:
      return "not_finite";
    case calibration::CalibrationStatus::kUnreachable:
      return "unreachable";
    case calibration::CalibrationStatus::kUnobservable:
      return "unobservable";
    case calibration::CalibrationStatus::kNotConverged:
      return "not_converged";
    case calibration::CalibrationStatus::kInvalidOptions:
      return "invalid_options";
  }
  return "";
}

void runCalibrate(const CalibrateOptions& o) {
  config::ArchiConfig config = loadArchi(o.robot);
  if (!o.offsets.empty()) {
    const std::vector<double> v = parseNumberList(o.offsets, 4, "--offsets");
    for (int i = 0; i < 4; ++i) {
      // The range simulation.drive_offsets has in the config, for the same reason.
      if (std::abs(v[static_cast<std::size_t>(i)]) > 5e-3)
        throw UsageError("--offsets: drive " + std::to_string(i + 1) + "'s " +
                         std::to_string(v[static_cast<std::size_t>(i)]) +
                         " m is beyond ±0.005 m (the config's simulation.drive_offsets range)");
      config.plant.drive_offsets[i] = v[static_cast<std::size_t>(i)];
    }
  }
  if (o.noise >= 0.0) config.plant.position_noise = o.noise;
  if (o.poses < 2) throw UsageError("--poses: expected at least 2");
  if (o.reference_drive < 0 || o.reference_drive > 4)
    throw UsageError("--reference-drive: expected 1 to 4 (or 0 for zero mean)");

  calibration::CalibrationPoseOptions design;
  design.count = o.poses;
  design.seed = o.seed;
  const calibration::CalibrationPoseSet set =
      calibration::designCalibrationPoses(config.model, design);
  const experiment::CalibrationRecording recording =
      experiment::recordArchiCalibration(config.model, config.control, config.plant, set.poses);
  if (!recording.plant_healthy) {
    std::fprintf(stderr, "nacelle-sim: calibrate: the simulated robot failed during the run\n");
    throw ExitCode{1};
  }

  const auto options = calibration::ArchiCalibrationOptions::asAsked(o.geometry, o.reference_drive);
  const ArchiCalibrationResult r =
      calibration::calibrateArchi(config.model, recording.readings, options);

  // The simulation knows the truth: in the same gauge, how far the estimate is from it.
  const archi::DriveVector& plant_offsets = config.plant.drive_offsets;
  const archi::DriveVector truth =
      o.reference_drive > 0
          ? archi::DriveVector((plant_offsets.array() - plant_offsets[o.reference_drive - 1]))
          : archi::DriveVector(plant_offsets.array() - plant_offsets.mean());
  const double error = (r.offsets - truth).lpNorm<Eigen::Infinity>();

  if (o.json) {
    json unobservable = json::array();
    for (const calibration::UnobservableDirection& u : r.unobservable)
      unobservable.push_back(
          {{"combination", calibration::describeDirection(u.weights, r.parameter_names)},
           {"singular_value", u.singular_value},
           {"gauge", u.gauge}});
    json out{{"status", statusName(r.status)},
             {"reason", r.reason},
             {"gauge", o.reference_drive > 0 ? "relative_to_drive" : "zero_mean"},
             {"reference_drive", o.reference_drive > 0 ? json(o.reference_drive) : json(nullptr)},
             {"poses_designed", set.poses.size()},
             {"readings", recording.readings.size()},
             {"refused_moves", recording.refused},
             {"not_at_rest", recording.not_at_rest},
             {"simulated_time", recording.simulated_time},
             {"max_rest_speed", recording.max_rest_speed},
             {"parameters", r.parameter_names},
             {"singular_values", toJson(r.singular_values)},
             {"observable_rank", r.observable_rank},
             {"condition_number", r.condition_number},
             {"unobservable", unobservable}};
    if (r.ok()) {
      out["offsets"] = toJson(r.offsets);
      out["offset_sigma"] = toJson(r.offset_sigma);
      out["true_offsets"] = toJson(truth);
      out["max_error"] = error;
      out["rms_before"] = r.rms_before;
      out["rms_after"] = r.rms_after;
      out["iterations"] = r.iterations;
      if (o.geometry) {
        out["arm_length"] = {{"value", r.arm_length}, {"sigma", r.arm_length_sigma}};
        out["nacelle_half_width"] = {{"value", r.half_width}, {"sigma", r.half_width_sigma}};
      }
    }
    std::cout << out.dump() << '\n';
  } else {
    std::printf("%zu poses designed (seed %u), %zu recorded at rest in %.1f s of virtual time",
                set.poses.size(), o.seed, recording.readings.size(), recording.simulated_time);
    if (!recording.refused.empty())
      std::printf(", %zu moves refused by the move check", recording.refused.size());
    if (!recording.not_at_rest.empty())
      std::printf(", %zu poses dropped (not at rest)", recording.not_at_rest.size());
    std::printf("\n%s", calibration::describe(r).c_str());
    if (r.ok()) {
      std::printf("plant's true offsets in the same gauge (mm):");
      for (int i = 0; i < 4; ++i) std::printf(" %+.4f", 1e3 * truth[i]);
      std::printf("\nlargest error: %.4f mm\n", 1e3 * error);
    }
  }
  if (!r.ok()) throw ExitCode{3};
}

}  // namespace

void addCalibrateCommands(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* c = app.add_subcommand(
      "calibrate", "ARCHI self-calibration on virtual time: drive offsets from the fourth encoder");
  addRobotOptions(*c, opt->robot);
  c->add_option("--poses", opt->poses, "Number of poses to record at")->default_val(30);
  c->add_option("--seed", opt->seed, "Seed of the pose design")->default_val(1);
  c->add_flag("--geometry", opt->geometry, "Estimate the arm length and nacelle half width too");
  c->add_option("--reference-drive", opt->reference_drive,
                "Report offsets relative to this drive (1-4); default: zero mean")
      ->default_val(0);
  c->add_option("--offsets", opt->offsets,
                "The plant's drive offsets O1,O2,O3,O4 (m), instead of simulation.drive_offsets");
  c->add_option("--noise", opt->noise,
                "The plant's encoder noise (m rms), instead of simulation.position_noise");
  c->add_flag("--json", opt->json, "Print one JSON object");
  c->callback([opt] { runCalibrate(*opt); });
}

}  // namespace nacelle::sim
