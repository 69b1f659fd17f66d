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

#include "common/program_execution.hpp"
#include "common/program_report.hpp"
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
program::ProgramPreview preview(const program::Program& p, const link::LinkMonitor& monitor,
                                const ProgramOptions& o) {
  const link::Status s = monitor.status();
  const config::ArchiConfig config = loadRobot(
      o, "archi", [](const std::filesystem::path& f) { return config::loadArchiConfig(f); });
  program::PreviewOptions options;
  // The robot's settings are its channels: what it runs now.
  const double preload = monitor.latestValue("preload");
  const double strategy = monitor.latestValue("strategy");
  options.preload = std::isfinite(preload) ? preload : config.control.preload;
  options.initial_strategy = strategy >= 0.0 && strategy <= 2.0
                                 ? static_cast<distribution::Strategy>(strategy)
                                 : distribution::Strategy::kMinEuclideanNorm;
  options.force_limit = o.limit;
  const archi::ArchiDynamics dynamics(config.model);
  return program::previewArchiProgram(p, dynamics, archi::Pose(s.pose[0], s.pose[1], s.pose[2]),
                                      options);
}

/// DexTAR: the preview from the robot's point and tracked assembly mode, with its blend's zone.
program::DextarProgramPreview dextarPreview(const program::Program& p,
                                            const link::LinkMonitor& monitor,
                                            const ProgramOptions& o) {
  const link::Status s = monitor.status();
  const config::DextarConfig config = loadRobot(
      o, "dextar", [](const std::filesystem::path& f) { return config::loadDextarConfig(f); });
  const control::FiveBarController controller(config.model, config.control);
  trajectory::FiveBarCheckLimits limits;
  const double zone = monitor.latestValue("alpha") * monitor.latestValue("epsilon");
  limits.zone = zone > 0.0 ? zone : config.control.alpha * config.control.epsilon;  // NaN too
  return program::previewDextarProgram(p, controller, five_bar::Point(s.pose[0], s.pose[1]),
                                       monitor.latestValue("assembly_mode") < 0.0 ? -1 : 1, limits);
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

  /// `commands`: the channels of the drives' commands (indices in the sample).
  void drain(link::TelemetryReader& reader, const std::vector<int>& commands) {
    link::TelemetrySample s;
    while (reader.next(s)) {
      if (s.motion != static_cast<std::uint32_t>(link::MotionKind::kTrajectory)) continue;
      for (int i : commands) peak = std::max(peak, std::abs(s.channels[i]));
    }
    if (reader.missed() > 0) complete = false;
  }
};

/// The channels StepPeak takes its peak over, that the previews predict: ARCHI's forces sent
/// "F1".."F4", DexTAR's torques asked "torque_asked1", "torque_asked2".
std::vector<int> commandChannels(const std::vector<link::ChannelInfo>& table, bool dextar) {
  std::vector<int> indices;
  for (int i = 1; i <= (dextar ? 2 : 4); ++i)
    if (const int k =
            link::channelIndex(table, (dextar ? "torque_asked" : "F") + std::to_string(i));
        k >= 0)
      indices.push_back(k);
  return indices;
}

/// Heartbeats until motion `id` ends; its link::MotionResult, kRunning if the RT was lost. Drains
/// `reader` into `peak` meanwhile.
std::uint32_t waitMotion(link::LinkClient& client, std::uint64_t id, link::TelemetryReader& reader,
                         const std::vector<int>& commands, StepPeak& peak) {
  // Our slot's own record of the motion, which another client's motion cannot overwrite;
  // absent for 2 s only if nacelle-rt was restarted under us.
  auto absent_since = std::chrono::steady_clock::now();
  while (true) {
    if (!client.heartbeat()) return 0;  // our slot was given away: the watchdog stopped it
    peak.drain(reader, commands);
    if (!client.rtAlive()) return 0;
    const link::Status s = client.status();
    const std::optional<std::uint32_t> ended = client.motionResult(s, id);
    if (!ended && std::chrono::steady_clock::now() - absent_since > std::chrono::seconds(2))
      return 0;
    if (ended) absent_since = std::chrono::steady_clock::now();
    if (ended && *ended != link::MotionResult::kRunning) {
      peak.drain(reader, commands);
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
    return robot == "archi" ? show(preview(p, monitor, o)) : show(dextarPreview(p, monitor, o));
  } catch (const BadProgram& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }
}

/// Each move's predicted peak for the strategy it runs with (DexTAR: its torque), by step and
/// pass, for the measured one beside it; throws BadProgram, or says why the preview refuses it
/// in `problem`.
std::map<std::pair<int, int>, double> predictedPeaks(const program::Program& p,
                                                     const std::string& robot,
                                                     const link::LinkMonitor& monitor,
                                                     const ProgramOptions& o,
                                                     std::string& problem) {
  std::map<std::pair<int, int>, double> predicted;
  if (robot == "archi") {
    const program::ProgramPreview v = preview(p, monitor, o);
    problem = v.problem;
    for (const program::StepPreview& s : v.steps)
      predicted[{s.step, s.pass}] = s.load[static_cast<std::size_t>(s.runs_with)].peak_force;
  } else {
    const program::DextarProgramPreview v = dextarPreview(p, monitor, o);
    problem = v.problem;
    for (const program::DextarStepPreview& s : v.steps) predicted[{s.step, s.pass}] = s.peak_torque;
  }
  return predicted;
}

/// One run of a program through nacelle-ctl: the cursor over its steps, the figures measured,
/// and the report at its end.
class ProgramRun {
 public:
  ProgramRun(link::LinkClient& client, const program::Program& program, const std::string& robot,
             std::map<std::pair<int, int>, double> predicted, bool json_output)
      : client_(client),
        program_(program),
        cursor_(program),
        commands_(commandChannels(client.channels(), robot == "dextar")),
        unit_(robot == "archi" ? "N" : "N*m"),
        predicted_(std::move(predicted)),
        json_output_(json_output),
        started_(std::chrono::steady_clock::now()) {}

  /// Every step of every pass; the exit status (0 done, 1 refused, stopped or lost).
  int run() {
    while (!cursor_.finished()) {
      const std::string step = where();
      const std::string why = runStep();
      if (!why.empty()) return finish(result_, step + ": " + why);
      cursor_.advance();
      if (!json_output_)
        std::fprintf(stderr, "nacelle-ctl: %s done (%d of %d)\n", step.c_str(), cursor_.done(),
                     cursor_.total());
    }
    return finish("done", "");
  }

 private:
  /// "step 2 (dwell)", "step 1 (move) of pass 2".
  std::string where() const {
    return "step " + std::to_string(cursor_.index() + 1) + " (" +
           program::stepName(cursor_.step().kind) + ")" +
           (program_.repeat > 1 ? " of pass " + std::to_string(cursor_.pass()) : "");
  }

  /// The current step, run to its end: why it did not end well (result_ says how), or "".
  std::string runStep() {
    const program::Step& step = cursor_.step();
    const std::optional<link::Command> c = common::stepCommand(step);
    if (!c) return dwell(step.duration);
    link::TelemetryReader reader = client_.telemetry(true);
    const link::Reply r = sendAndWait(client_, *c);
    result_ = "refused";
    if (r.status != link::ReplyStatus::kAccepted) return r.text;
    if (step.kind == program::StepKind::kStrategy) return {};  // accepted is done
    StepPeak peak;
    const std::uint32_t result = waitMotion(client_, r.command_id, reader, commands_, peak);
    report(peak);
    result_ = result == link::MotionResult::kRunning ? "lost" : "stopped";
    return common::motionEndProblem(result, client_.status());
  }

  /// Holding: the program goes on only while the robot holds, enabled.
  std::string dwell(double duration) {
    result_ = "stopped";
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
    while (std::chrono::steady_clock::now() < end) {
      client_.heartbeat();
      if (std::string problem = common::dwellProblem(client_.status()); !problem.empty())
        return problem;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return {};
  }

  /// A move's measured peak beside the preview's (a repeated pass the preview lists once when
  /// it is the same as the first).
  void report(const StepPeak& peak) {
    const int step = cursor_.index() + 1, pass = cursor_.pass();
    auto it = predicted_.find({step, pass});
    if (it == predicted_.end()) it = predicted_.find({step, 1});
    json m = {
        {"step", step},      {"pass", pass},  {"kind", program::stepName(cursor_.step().kind)},
        {"peak", peak.peak}, {"unit", unit_}, {"complete", peak.complete}};
    if (it != predicted_.end()) m["predicted_peak"] = it->second;
    measured_.push_back(m);
    if (!json_output_)
      std::fprintf(stderr, "nacelle-ctl: %s: peak %.2f %s%s%s\n", where().c_str(), peak.peak, unit_,
                   it != predicted_.end()
                       ? (", predicted " + std::to_string(it->second).substr(0, 6)).c_str()
                       : "",
                   peak.complete ? "" : " (telemetry overran: a lower bound)");
  }

  int finish(const char* result, const std::string& why) {
    const link::Status s = client_.status();
    const int done = cursor_.done(), total = cursor_.total();
    if (json_output_)
      std::cout << jsonText(json{{"result", result},
                                 {"steps_done", done},
                                 {"steps", total},
                                 {"measured", measured_},
                                 {"why", why},
                                 {"seconds", std::chrono::duration<double>(
                                                 std::chrono::steady_clock::now() - started_)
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
  }

  link::LinkClient& client_;
  const program::Program& program_;
  common::ProgramCursor cursor_;
  std::vector<int> commands_;  ///< StepPeak's channels
  const char* unit_;
  std::map<std::pair<int, int>, double> predicted_;
  bool json_output_;
  std::chrono::steady_clock::time_point started_;
  json measured_ = json::array();
  const char* result_ = "stopped";  ///< how the step that ended the run ended
};

int runProgram(const std::string& name, const ProgramOptions& o, bool json_output) {
  link::LinkClient client(name);
  const std::string robot = robotOf(client);
  program::Program p;
  std::map<std::pair<int, int>, double> predicted;
  try {
    p = load(o, robot);
    std::string problem;
    predicted = predictedPeaks(p, robot, client, o, problem);
    if (!problem.empty()) {
      std::fprintf(stderr, "nacelle-ctl: program refused before it ran: %s\n", problem.c_str());
      return 1;
    }
  } catch (const BadProgram& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }
  return ProgramRun(client, p, robot, std::move(predicted), json_output).run();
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
