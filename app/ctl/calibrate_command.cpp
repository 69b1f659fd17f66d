// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/calibrate_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "calibration/archi_calibration_poses.hpp"
#include "calibration/archi_self_calibration.hpp"
#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "ctl/link_requests.hpp"
#include "ctl/output.hpp"
#include "link/link_client.hpp"
#include "telemetry/archi_channels.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::ctl {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

struct CalibrateOptions {
  std::string config;  ///< the robot config nacelle-rt runs (its geometry); empty: shipped
  int poses = 30;
  unsigned seed = 1;
  int reference_drive = 0;  ///< 1-4, 0: zero mean
  bool geometry = false;
  double speed = 0.05;  ///< m/s of the nacelle centre between poses
};

/// The four drives' mean reading over `duration`, and whether they kept still meanwhile
/// (each drive's first and second halves agree within `still`).
struct Reading {
  archi::DriveVector mean = archi::DriveVector::Zero();
  double drift = 0.0;  ///< m, largest difference of the halves' means
  int samples = 0;
};

Reading readAtRest(link::LinkClient& client, std::chrono::milliseconds duration) {
  link::TelemetryReader telemetry = client.telemetry(true);
  const telemetry::ChannelReader<telemetry::ArchiRecord> record(client.channels());
  std::vector<archi::DriveVector> q;
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    client.heartbeat();
    link::TelemetrySample s;
    while (telemetry.next(s)) {
      const telemetry::ArchiRecord r = record.read(s);
      q.emplace_back(r.q[0], r.q[1], r.q[2], r.q[3]);
    }
    std::this_thread::sleep_for(5ms);
  }
  Reading r;
  r.samples = static_cast<int>(q.size());
  if (q.size() < 4) return r;
  archi::DriveVector first = archi::DriveVector::Zero(), second = archi::DriveVector::Zero();
  const std::size_t half = q.size() / 2;
  for (std::size_t i = 0; i < q.size(); ++i) (i < half ? first : second) += q[i];
  first /= static_cast<double>(half);
  second /= static_cast<double>(q.size() - half);
  r.mean = (first * static_cast<double>(half) + second * static_cast<double>(q.size() - half)) /
           static_cast<double>(q.size());
  r.drift = (first - second).lpNorm<Eigen::Infinity>();
  return r;
}

int runCalibrate(const GlobalOptions& g, const CalibrateOptions& o) {
  if (o.poses < 2 || o.poses > 200) throw Usage("--poses: expected 2 to 200");
  if (o.reference_drive < 0 || o.reference_drive > 4)
    throw Usage("--reference-drive: expected 1 to 4 (or 0 for zero mean)");
  if (!(o.speed > 0.0 && o.speed <= 0.5)) throw Usage("--speed: expected (0, 0.5] m/s");
  archi::ArchiModel model;
  try {
    model = config::loadArchiConfig(o.config.empty() ? config::defaultRobotConfig("archi")
                                                     : std::filesystem::path(o.config))
                .model;
  } catch (const config::ConfigError& e) {
    throw Usage(e.what());
  }
  link::LinkClient client(g.name);
  if (client.robotName() != "archi")
    throw Usage(
        "calibrate: the drive offsets from the fourth encoder are ARCHI's (four drives, "
        "three degrees of freedom); this nacelle-rt runs " +
        client.robotName());
  const link::Status start = client.status();
  if (start.state != link::MachineState::kEnabled) {
    std::fprintf(stderr,
                 "nacelle-ctl: calibrate moves the robot through its poses: enable it first (it "
                 "is %s)\n",
                 link::stateName(start.state).data());
    return 1;
  }

  calibration::CalibrationPoseOptions design;
  design.count = o.poses;
  design.seed = o.seed;
  const calibration::CalibrationPoseSet set = calibration::designCalibrationPoses(model, design);
  std::vector<archi::DriveVector> readings;
  std::vector<int> skipped;
  archi::Pose at(start.pose[0], start.pose[1], start.pose[2]);
  const bool quiet = g.json_output;
  for (std::size_t k = 0; k < set.poses.size(); ++k) {
    const archi::Pose& pose = set.poses[k];
    // Slow: a quintic peaks at 1.875 times its mean speed; θ turns at a mean of 10 rad per m
    // of --speed (0.5 rad/s at the default 0.05 m/s).
    const double duration = std::max({0.5, 1.875 * (pose.head<2>() - at.head<2>()).norm() / o.speed,
                                      1.875 * std::abs(pose.z() - at.z()) / (10.0 * o.speed)});
    std::string why;
    if (!moveAndWait(client, pose.data(), duration, why)) {
      std::fprintf(stderr, "nacelle-ctl: calibrate: pose %zu of %zu (%.4f, %.4f, %.4f): %s\n",
                   k + 1, set.poses.size(), pose.x(), pose.y(), pose.z(), why.c_str());
      if (why.rfind("refused", 0) == 0) {  // out of reach for this robot: the others serve
        skipped.push_back(static_cast<int>(k));
        continue;
      }
      return 1;
    }
    at = pose;
    if (!keepAlive(client, 500ms)) {
      std::fprintf(stderr, "nacelle-ctl: calibrate: lost nacelle-rt\n");
      return 1;
    }
    const Reading r = readAtRest(client, 200ms);
    // At rest as a real robot tells it, from its readings: a drift of the halves above 5 µm is
    // a robot still settling (or pushed), not a reading to fit.
    if (r.samples < 4 || r.drift > 5e-6) {
      skipped.push_back(static_cast<int>(k));
      continue;
    }
    readings.push_back(r.mean);
    if (!quiet) std::fprintf(stderr, "pose %zu of %zu read\n", k + 1, set.poses.size());
  }

  const auto options = calibration::ArchiCalibrationOptions::asAsked(o.geometry, o.reference_drive);
  const calibration::ArchiCalibrationResult r =
      calibration::calibrateArchi(model, readings, options);
  if (g.json_output) {
    json out{{"solved", r.ok()},
             {"reason", r.reason},
             {"gauge", o.reference_drive > 0 ? "relative_to_drive" : "zero_mean"},
             {"readings", readings.size()},
             {"skipped_poses", skipped},
             {"observable_rank", r.observable_rank},
             {"condition_number", r.condition_number}};
    if (r.ok()) {
      out["offsets"] = {r.offsets[0], r.offsets[1], r.offsets[2], r.offsets[3]};
      out["offset_sigma"] = {r.offset_sigma[0], r.offset_sigma[1], r.offset_sigma[2],
                             r.offset_sigma[3]};
      out["rms_before"] = r.rms_before;
      out["rms_after"] = r.rms_after;
    }
    std::cout << jsonText(out) << '\n';
  } else {
    std::printf("%zu readings at rest (%zu poses skipped)\n%s", readings.size(), skipped.size(),
                calibration::describe(r).c_str());
    if (r.ok()) {
      // A reading is position-scale × count + position-offset: the offset found is what each
      // reading has too much, so it comes off the drive's position-offset.
      std::printf(
          "to correct the readings (drives off): nacelle.drive.N.position-offset in HAL, or "
          "hardware.position_offset[N-1] in the robot config:\n");
      for (int i = 0; i < 4; ++i)
        std::printf("  drive %d reads %.4f mm too %s: position-offset %s %.6f m\n", i + 1,
                    1e3 * std::abs(r.offsets[i]), r.offsets[i] >= 0.0 ? "high" : "low",
                    r.offsets[i] >= 0.0 ? "-=" : "+=", std::abs(r.offsets[i]));
    }
  }
  return r.ok() ? 0 : 3;
}

}  // namespace

void addCalibrateCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* c = app.add_subcommand(
      "calibrate",
      "ARCHI: move slowly through designed poses, read the four drives at rest at each and solve "
      "for the drive offsets from the loop closure (enabled, homed; the robot moves)");
  c->add_option("--config", o->config,
                "The robot config nacelle-rt runs (its geometry); default the shipped one");
  c->add_option("--poses", o->poses, "Poses to read at")->default_val(30);
  c->add_option("--seed", o->seed, "Seed of the pose design")->default_val(1u);
  c->add_option("--reference-drive", o->reference_drive,
                "Offsets relative to this drive (1-4); default zero mean")
      ->default_val(0);
  c->add_flag("--geometry", o->geometry, "Estimate the arm length and nacelle half width too");
  c->add_option("--speed", o->speed,
                "m/s of the nacelle centre between poses (and 10 rad/s per m/s of turn)")
      ->default_val(0.05);
  commands.push_back({c, [&global, o] { return runCalibrate(global, *o); }});
}

}  // namespace nacelle::ctl
