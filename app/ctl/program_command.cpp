// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/program_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/program_report.hpp"
#include "common/program_step_command.hpp"
#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "ctl/output.hpp"
#include "link/link_client.hpp"
#include "link/link_names.hpp"

namespace nacelle::ctl {
namespace {

using nlohmann::json;
using program::StepKind;

struct ProgramOptions {
  std::string file;
  std::string config;  ///< the robot model for the preview; empty: the shipped one
  double limit = 0.0;  ///< the force limit the preview reports against (N); 0: the drives'
};

struct BadProgram : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string robotOf(const link::LinkMonitor& rt) {
  return rt.robotName();
}

program::Program load(const ProgramOptions& o, const std::string& robot) {
  try {
    return config::loadProgram(o.file, robot);
  } catch (const config::ConfigError& e) {
    throw BadProgram(std::string("program: ") + e.what());
  }
}

/// The robot's configuration for the preview: --config, or the shipped one.
template <class Load>
auto loadRobot(const ProgramOptions& o, const char* robot, Load load) {
  const std::filesystem::path file =
      o.config.empty() ? config::defaultRobotConfig(robot) : std::filesystem::path(o.config);
  try {
    return load(file);
  } catch (const config::ConfigError& e) {
    throw BadProgram(std::string("robot configuration: ") + e.what());
  }
}

/// The preview from where the robot is now, with what it runs now.
program::ProgramPreview preview(const program::Program& p, const link::Status& s,
                                const ProgramOptions& o) {
  const config::ArchiConfig config = loadRobot(
      o, "archi", [](const std::filesystem::path& f) { return config::loadArchiConfig(f); });
  program::PreviewOptions options;
  options.preload = s.preload;
  options.initial_strategy =
      static_cast<distribution::Strategy>(std::min<std::uint32_t>(s.strategy, 2));
  options.force_limit = o.limit;
  const archi::ArchiDynamics dynamics(config.model);
  return program::previewArchiProgram(p, dynamics, archi::Pose(s.pose[0], s.pose[1], s.pose[2]),
                                      options);
}

/// DexTAR: the preview from the robot's point and tracked assembly mode, with its blend's zone.
program::DextarProgramPreview dextarPreview(const program::Program& p, const link::Status& s,
                                            const ProgramOptions& o) {
  const config::DextarConfig config = loadRobot(
      o, "dextar", [](const std::filesystem::path& f) { return config::loadDextarConfig(f); });
  const control::FiveBarController controller(config.model, config.control);
  trajectory::FiveBarCheckLimits limits;
  limits.zone = s.alpha * s.epsilon > 0.0 ? s.alpha * s.epsilon
                                          : config.control.alpha * config.control.epsilon;
  return program::previewDextarProgram(p, controller, five_bar::Point(s.pose[0], s.pose[1]),
                                       s.assembly_mode >= 0 ? 1 : -1, limits);
}

/// Sends `c` and waits for its reply, nacelle-rt's check of a move included (up to 10 s).
link::Reply sendAndWait(link::LinkClient& client, const link::Command& c) {
  const std::uint64_t id = client.send(c);
  for (int i = 0; i < 10; ++i) {
    client.heartbeat();
    if (const auto r = client.waitReply(id, std::chrono::milliseconds(1000))) return *r;
  }
  throw link::LinkError("no reply from nacelle-rt within 10 s");
}

/// The largest |command| a step asked of the drives while its trajectory ran, from the
/// telemetry of every cycle: ARCHI the forces sent (N), DexTAR the torque the controller asked
/// before the ±limit (N·m), as the previews predict them.
struct StepPeak {
  double peak = 0.0;
  bool complete = true;  ///< false: the telemetry ring overran (a sample was missed)

  void drain(link::TelemetryReader& reader, bool dextar) {
    link::TelemetrySample s;
    while (reader.next(s)) {
      if (s.motion != static_cast<std::uint32_t>(link::MotionKind::kTrajectory)) continue;
      for (int i = 0; i < (dextar ? 2 : 4); ++i)
        peak = std::max(peak, std::abs(dextar ? s.torque[i] : s.applied[i]));
    }
    if (reader.missed() > 0) complete = false;
  }
};

/// Heartbeats until motion `id` ends; its link::MotionResult, kRunning if the RT was lost. Drains
/// `reader` into `peak` meanwhile.
std::uint32_t waitMotion(link::LinkClient& client, std::uint64_t id, link::TelemetryReader& reader,
                         bool dextar, StepPeak& peak) {
  // Our slot's own record of the motion, which another client's motion cannot overwrite;
  // absent for 2 s only if nacelle-rt was restarted under us.
  auto absent_since = std::chrono::steady_clock::now();
  while (true) {
    if (!client.heartbeat()) return 0;  // our slot was given away: the watchdog stopped it
    peak.drain(reader, dextar);
    if (!client.rtAlive()) return 0;
    const link::Status s = client.status();
    const std::optional<std::uint32_t> ended = client.motionResult(s, id);
    if (!ended && std::chrono::steady_clock::now() - absent_since > std::chrono::seconds(2))
      return 0;
    if (ended) absent_since = std::chrono::steady_clock::now();
    if (ended && *ended != link::MotionResult::kRunning) {
      peak.drain(reader, dextar);
      return *ended;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int checkProgram(const std::string& name, const ProgramOptions& o, bool json_output) {
  const link::LinkMonitor monitor(name);
  const std::string robot = robotOf(monitor);
  try {
    const program::Program p = load(o, robot);
    // Either robot's preview, printed the same way.
    const auto show = [&](const auto& v) {
      if (json_output)
        std::cout << jsonText(report::previewJson(p, v)) << '\n';
      else
        report::printPreview(v);
      if (!v.ok) std::fprintf(stderr, "nacelle-ctl: program refused: %s\n", v.problem.c_str());
      return v.ok ? 0 : 1;
    };
    return robot == "archi" ? show(preview(p, monitor.status(), o))
                            : show(dextarPreview(p, monitor.status(), o));
  } catch (const BadProgram& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }
}

int runProgram(const std::string& name, const ProgramOptions& o, bool json_output) {
  link::LinkClient client(name);
  const std::string robot = robotOf(client);
  program::Program p;
  // Each move's predicted peak for the strategy it runs with (DexTAR: its torque), by step and
  // pass, for the measured one beside it.
  std::map<std::pair<int, int>, double> predicted;
  try {
    p = load(o, robot);
    std::string problem;
    if (robot == "archi") {
      const program::ProgramPreview v = preview(p, client.status(), o);
      problem = v.problem;
      for (const program::StepPreview& s : v.steps)
        predicted[{s.step, s.pass}] = s.load[static_cast<std::size_t>(s.runs_with)].peak_force;
    } else {
      const program::DextarProgramPreview v = dextarPreview(p, client.status(), o);
      problem = v.problem;
      for (const program::DextarStepPreview& s : v.steps)
        predicted[{s.step, s.pass}] = s.peak_torque;
    }
    if (!problem.empty()) {
      std::fprintf(stderr, "nacelle-ctl: program refused before it ran: %s\n", problem.c_str());
      return 1;
    }
  } catch (const BadProgram& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }
  const auto started = std::chrono::steady_clock::now();
  int done = 0;
  const int total = static_cast<int>(p.steps.size()) * p.repeat;
  const bool dextar = robot == "dextar";
  const char* unit = robot == "archi" ? "N" : "N*m";
  json measured_steps = json::array();
  const auto finish = [&](const char* result, const std::string& why) {
    const link::Status s = client.status();
    if (json_output)
      std::cout << jsonText(json{{"result", result},
                                 {"steps_done", done},
                                 {"steps", total},
                                 {"measured", measured_steps},
                                 {"why", why},
                                 {"seconds", std::chrono::duration<double>(
                                                 std::chrono::steady_clock::now() - started)
                                                 .count()},
                                 {"pose", {s.pose[0], s.pose[1], s.pose[2]}}})
                << '\n';
    else if (why.empty())
      std::printf("program %s: %d of %d steps, at (%.4f, %.4f, %.4f)\n", result, done, total,
                  s.pose[0], s.pose[1], s.pose[2]);
    else
      std::fprintf(stderr, "nacelle-ctl: program %s after %d of %d steps: %s\n", result, done,
                   total, why.c_str());
    return why.empty() ? 0 : 1;
  };
  for (int pass = 1; pass <= p.repeat; ++pass) {
    for (std::size_t k = 0; k < p.steps.size(); ++k) {
      const program::Step& step = p.steps[k];
      const std::string where = "step " + std::to_string(k + 1) + " (" +
                                program::stepName(step.kind) + ")" +
                                (p.repeat > 1 ? " of pass " + std::to_string(pass) : "");
      const std::optional<link::Command> c = common::stepCommand(step);
      switch (step.kind) {
        case StepKind::kMove:
        case StepKind::kCrossing: {
          link::TelemetryReader reader = client.telemetry(true);
          const link::Reply r = sendAndWait(client, *c);
          if (r.status != link::ReplyStatus::kAccepted)
            return finish("refused", where + ": " + r.text);
          StepPeak peak;
          const std::uint32_t result = waitMotion(client, r.command_id, reader, dextar, peak);
          // The preview lists a repeated pass once when it is the same as the first.
          auto it = predicted.find({static_cast<int>(k) + 1, pass});
          if (it == predicted.end()) it = predicted.find({static_cast<int>(k) + 1, 1});
          json m = {{"step", k + 1},     {"pass", pass}, {"kind", program::stepName(step.kind)},
                    {"peak", peak.peak}, {"unit", unit}, {"complete", peak.complete}};
          if (it != predicted.end()) m["predicted_peak"] = it->second;
          measured_steps.push_back(m);
          if (!json_output)
            std::fprintf(stderr, "nacelle-ctl: %s: peak %.2f %s%s%s\n", where.c_str(), peak.peak,
                         unit,
                         it != predicted.end()
                             ? (", predicted " + std::to_string(it->second).substr(0, 6)).c_str()
                             : "",
                         peak.complete ? "" : " (telemetry overran: a lower bound)");
          if (result != link::MotionResult::kDone) {
            const link::Status s = client.status();
            const bool lost = result == link::MotionResult::kRunning;
            return finish(lost ? "lost" : "stopped",
                          where + (lost ? ": lost nacelle-rt, its record of the motion or this "
                                          "client's slot"
                                   : result == link::MotionResult::kStopped
                                       ? ": the motion was stopped"
                                       : std::string(": fault: ") + s.fault));
          }
          break;
        }
        case StepKind::kDwell: {
          // Holding: the program goes on only while the robot holds, enabled.
          const auto end =
              std::chrono::steady_clock::now() + std::chrono::duration<double>(step.duration);
          while (std::chrono::steady_clock::now() < end) {
            client.heartbeat();
            const link::Status s = client.status();
            if (s.state != link::MachineState::kEnabled)
              return finish("stopped", where + ": the robot left hold (" +
                                           std::string(link::stateName(s.state)) + ")");
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
          break;
        }
        case StepKind::kStrategy: {
          const link::Reply r = sendAndWait(client, *c);
          if (r.status != link::ReplyStatus::kAccepted)
            return finish("refused", where + ": " + r.text);
          break;
        }
      }
      ++done;
      if (!json_output)
        std::fprintf(stderr, "nacelle-ctl: %s done (%d of %d)\n", where.c_str(), done, total);
    }
  }
  return finish("done", "");
}

}  // namespace

void addProgramCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto o = std::make_shared<ProgramOptions>();
  CLI::App* program = app.add_subcommand("program", "Trajectory programs (YAML): check or run");
  program->require_subcommand(1);
  CLI::App* check = program->add_subcommand(
      "check", "Check and preview a program from the robot's pose (no slot, nothing moves)");
  CLI::App* run =
      program->add_subcommand("run", "Check a program, then run its steps; returns when it ends");
  for (CLI::App* c : {check, run}) {
    c->add_option("file", o->file, "The program (YAML, format: nacelle-program)")->required();
    c->add_option("--config", o->config,
                  "Robot model for the preview (default the shipped one; nacelle-rt checks each "
                  "move with its own)");
  }
  check->add_option("--limit", o->limit, "Force limit to report against (N; default the drives')");
  commands.push_back(
      {check, [&global, o] { return checkProgram(global.name, *o, global.json_output); }});
  commands.push_back(
      {run, [&global, o] { return runProgram(global.name, *o, global.json_output); }});
}

}  // namespace nacelle::ctl
