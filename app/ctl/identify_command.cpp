// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/identify_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "common/identification_pipeline.hpp"
#include "common/machine_excitation.hpp"
#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "ctl/link_requests.hpp"
#include "link/link_client.hpp"
#include "link/link_names.hpp"

namespace nacelle::ctl {
namespace {

using namespace std::chrono_literals;
namespace id = identification;

struct IdentifyOptions {
  std::string config;  ///< the robot config nacelle-rt runs; empty: the shipped one
  std::string out;
  unsigned seed = 1;
  int periods = 0, validation_periods = 0;  ///< 0: the design's
  double approach_speed = 0.05;             ///< m/s to each run's start
};

/// The machine refused or stopped a run (exit 1): nothing is identified from it.
struct RunFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One run as the telemetry showed it: every cycle of the excitation, in order.
struct Recorded {
  std::vector<identify::ExcitationSample> samples;
  double period = 0.0;  ///< s, the machine's control period
};

/// The recording as it came, before anything refuses it: never lost.
void save(const std::filesystem::path& file, const Recorded& r, int drives) {
  if (!identify::saveRecordingCsv(file, r.samples, drives))
    throw identify::CannotIdentify("--out: cannot write " + file.string());
}

/// Moves slowly to `start`, sends the series, runs the excitation and records it; RunFailed
/// when the machine refuses or stops it, CannotIdentify when the recording has a gap.
Recorded runOnMachine(link::LinkClient& client, const double (&start)[3],
                      const trajectory::FourierCoefficients& a,
                      const trajectory::FourierCoefficients& b, double period, int periods,
                      double approach_speed, const char* what, bool quiet) {
  const link::Status now = client.status();
  const double duration = identify::approachDuration(now.pose, start, approach_speed);
  std::string why;
  if (!moveAndWait(client, start, duration, why))
    throw RunFailed(std::string("the move to the ") + what + "'s start: " + why);
  if (!keepAlive(client, 300ms)) throw RunFailed("lost nacelle-rt at the start");

  // The reader first: no cycle of the run is published before it looks.
  link::TelemetryReader telemetry = client.telemetry(true);
  const std::vector<link::Command> commands =
      identify::excitationCommands(a, b, start, period, periods);
  for (std::size_t k = 0; k + 1 < commands.size(); ++k) {
    const link::Reply r = client.request(commands[k], 2000ms);
    if (r.status != link::ReplyStatus::kAccepted)
      throw RunFailed(std::string("the ") + what + "'s series refused: " + r.text);
  }
  const std::uint64_t excite_id = client.send(commands.back());
  // The move check takes a few hundred cycles.
  const std::optional<link::Reply> reply = client.waitReply(excite_id, 10s);
  if (!reply) throw RunFailed(std::string("no answer to the ") + what + " within 10 s");
  if (reply->status != link::ReplyStatus::kAccepted)
    throw RunFailed(std::string("the ") + what + " was refused before it moved: " + reply->text);
  if (!quiet)
    std::fprintf(stderr, "%s: %d period%s of %.3g s running\n", what, periods,
                 periods == 1 ? "" : "s", period);

  Recorded r;
  r.period = static_cast<double>(client.header().period_ns) * 1e-9;
  const identify::ExcitationChannels channels =
      client.robotName() == "dextar" ? identify::ExcitationChannels::fiveBar(client.channels())
                                     : identify::ExcitationChannels::archi(client.channels());
  if (!channels.missing().empty())
    throw RunFailed("nacelle-rt publishes no channel " + channels.missing() + " to record");
  const std::uint64_t missed_before = telemetry.missed();
  const auto drain = [&] {
    link::TelemetrySample s;
    while (telemetry.next(s))
      if (s.excitation_period != 0) r.samples.push_back(channels.read(s));
  };
  std::uint32_t last_period = 0;
  while (true) {
    if (!client.heartbeat() || !client.rtAlive())
      throw RunFailed(std::string("lost nacelle-rt (or this client's slot) during the ") + what);
    drain();
    const link::Status s = client.status();
    const std::optional<std::uint32_t> ended = client.motionResult(s, excite_id);
    if (ended && *ended == link::MotionResult::kDone) break;
    if (ended && *ended != link::MotionResult::kRunning)
      throw RunFailed(std::string("the ") + what + " ended " +
                      std::string(link::motionResultName(*ended)) + ": " + s.fault);
    if (!quiet && !r.samples.empty() && r.samples.back().excitation_period != last_period) {
      last_period = r.samples.back().excitation_period;
      std::fprintf(stderr, "  period %u of %d\n", last_period, periods);
    }
    std::this_thread::sleep_for(5ms);
  }
  // The run's last cycles were published before the status that ended it.
  std::this_thread::sleep_for(20ms);
  drain();
  if (telemetry.missed() != missed_before)
    throw identify::CannotIdentify(std::string("the ") + what + "'s recording lost " +
                                   std::to_string(telemetry.missed() - missed_before) +
                                   " telemetry samples (this client fell behind)");
  if (const std::string gap = identify::recordingGap(r.samples, std::string("the ") + what);
      !gap.empty())
    throw identify::CannotIdentify(gap);
  return r;
}

std::filesystem::path prepareOut(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw Usage("--out: cannot create directory '" + dir + "'");
  return dir;
}

/// The config nacelle-rt runs must be the one given: its limit says so cheaply.
void requireSameLimit(const link::Status& s, double limit, const std::string& config) {
  if (std::abs(s.drive_limit - limit) <= 1e-9 * std::max(1.0, limit)) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "%s is not the config this nacelle-rt runs (its drive limit is %g, the "
                "config's %g): give the one it was started with (--config)",
                config.c_str(), s.drive_limit, limit);
  throw Usage(text);
}

int runIdentify(const GlobalOptions& g, const IdentifyOptions& o) {
  if (o.periods < 0 || o.periods > 100) throw Usage("--periods: expected 1 to 100");
  if (o.validation_periods < 0 || o.validation_periods > 100)
    throw Usage("--validation-periods: expected 1 to 100");
  if (!(o.approach_speed > 0.0 && o.approach_speed <= 0.5))
    throw Usage("--approach-speed: expected (0, 0.5] m/s");
  link::LinkClient client(g.name);
  // The identification knows ARCHI's and DexTAR's dynamic models; another robot module has none.
  const std::string robot = client.robotName();
  if (robot != "archi" && robot != "dextar") {
    std::fprintf(stderr,
                 "nacelle-ctl: identify: nacelle-rt '%s' runs %s, which has no dynamic "
                 "model to identify (ARCHI and DexTAR have)\n",
                 g.name.c_str(), robot.c_str());
    return 1;
  }
  const bool dextar = robot == "dextar";
  const std::filesystem::path config_file =
      o.config.empty() ? config::defaultRobotConfig(dextar ? "dextar" : "archi")
                       : std::filesystem::path(o.config);
  const link::Status start = client.status();
  if (start.state != link::MachineState::kEnabled) {
    std::fprintf(stderr,
                 "nacelle-ctl: identify runs the robot through its excitation: enable it first "
                 "(it is %s)\n",
                 link::stateName(start.state).data());
    return 1;
  }
  const std::filesystem::path dir = prepareOut(o.out);
  identify::IdentifyRun run;
  run.program = "nacelle-ctl identify";
  run.command = "nacelle-ctl identify --seed " + std::to_string(o.seed);
  run.seed = o.seed;
  run.date = identify::todayUtc();
  run.periods = o.periods;
  run.validation_periods = o.validation_periods;
  const bool quiet = g.json_output;
  int run_index = 0;
  try {
    if (dextar) {
      config::DextarConfig c;
      try {
        c = config::loadDextarConfig(config_file);
      } catch (const config::ConfigError& e) {
        throw Usage(e.what());
      }
      requireSameLimit(start, c.control.torque_limit, config_file.string());
      identify::identifyDextarRobot(
          c, config_file, dir, run, [&](const id::FiveBarExcitation& e, const char* what) {
            const double at[3] = {e.start.x(), e.start.y(), 0.0};
            const Recorded r = runOnMachine(client, at, e.a, e.b, e.period, e.periods,
                                            o.approach_speed, what, quiet);
            save(dir / (run_index++ == 0 ? "excitation.csv" : "validation.csv"), r, 2);
            return identify::fiveBarRecording(r.samples, r.period);
          });
    } else {
      config::ArchiConfig c;
      try {
        c = config::loadArchiConfig(config_file);
      } catch (const config::ConfigError& e) {
        throw Usage(e.what());
      }
      requireSameLimit(start, archi::maxDriveForce(c.model), config_file.string());
      identify::identifyArchiRobot(
          c, config_file, dir, run, [&](const id::ArchiExcitation& e, const char* what) {
            const double at[3] = {e.start.x(), e.start.y(), e.start.z()};
            const Recorded r = runOnMachine(client, at, e.a, e.b, e.period, e.periods,
                                            o.approach_speed, what, quiet);
            save(dir / (run_index++ == 0 ? "excitation.csv" : "validation.csv"), r, 4);
            return identify::archiRecording(r.samples, r.period);
          });
    }
  } catch (const RunFailed& e) {
    std::fprintf(stderr, "nacelle-ctl: identify: %s\n", e.what());
    return 1;
  } catch (const identify::CannotIdentify& e) {
    std::fprintf(stderr, "nacelle-ctl: identify: cannot identify: %s\n", e.what());
    return 3;
  }
  return 0;
}

}  // namespace

void addIdentifyCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* c = app.add_subcommand(
      "identify",
      "Identify the robot's dynamic parameters: design an excitation and a validation run, run "
      "both on the machine (enabled, homed; the robot moves), write DIR/identified.yaml, "
      "DIR/report.json and the recordings (excitation.csv, validation.csv). ARCHI: correct the "
      "drive offsets first (nacelle-ctl calibrate)");
  c->add_option("--config", o->config,
                "The robot config nacelle-rt runs (its model); default the shipped one");
  c->add_option("--out", o->out, "Folder for identified.yaml, report.json and the recordings")
      ->required();
  c->add_option("--seed", o->seed, "Seed of the excitation's design (the same seed, the same run)")
      ->default_val(1u);
  c->add_option("--periods", o->periods,
                "Periods of the excitation (default: the design's, ARCHI 4 of 5 s, DexTAR 10 of "
                "1 s)");
  c->add_option("--validation-periods", o->validation_periods,
                "Periods of the validation run (default ARCHI 2 of 3.7 s, DexTAR 5 of 0.8 s)");
  c->add_option("--approach-speed", o->approach_speed, "m/s to each run's start")
      ->default_val(0.05);
  commands.push_back({c, [&global, o] { return runIdentify(global, *o); }});
}

}  // namespace nacelle::ctl
