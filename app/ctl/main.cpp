// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-ctl: command-line client of a running nacelle-rt.
//
// Exit status: 0 done; 1 the command was rejected or the motion did not complete (stopped,
// faulted, watchdog); 2 bad usage or no nacelle-rt to talk to.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ctl/json_text.hpp"
#include "ctl/program_command.hpp"
#include "distribution/force_distribution.hpp"
#include "licence.hpp"
#include "link/link_client.hpp"
#include "trajectory/motion_profile.hpp"

namespace {

using namespace nacelle;
using nlohmann::json;

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      throw Usage(what + ": '" + item + "' is not a number");
    if (!std::isfinite(v)) throw Usage(what + ": '" + item + "' is not a finite number");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count)
    throw Usage(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" +
                text + "'");
  return out;
}

json statusJson(const link::Status& s) {
  return {
      {"state", link::stateName(s.state)},
      {"motion", link::motionName(s.motion)},
      {"strategy", distribution::strategyName(static_cast<distribution::Strategy>(s.strategy))},
      {"fault", s.fault},
      {"cycle", s.cycle},
      {"time", s.time},
      {"pose", {s.pose[0], s.pose[1], s.pose[2]}},
      {"preload", s.preload},
      {"gains", {{"natural_frequency", s.natural_frequency}, {"damping_ratio", s.damping_ratio}}},
      {"wake_latency_us",
       {{"p50", s.wake_latency.p50}, {"p99", s.wake_latency.p99}, {"max", s.wake_latency.max}}},
      {"compute_us", {{"p50", s.compute.p50}, {"p99", s.compute.p99}, {"max", s.compute.max}}},
      {"overruns", s.overruns},
      {"motion_owner", s.motion_owner},
      {"epsilon", s.epsilon},
      {"alpha", s.alpha},
      {"eta", {s.eta[0], s.eta[1]}},
      {"assembly_mode", s.assembly_mode},
      {"estop_pid", s.estop_pid},
      {"estop_ns", s.estop_ns},
      {"rt_heartbeat_ns", s.rt_heartbeat_ns},
      {"limit_recovery", s.recovery != 0},
      {"realtime",
       {{"sched_fifo", (s.rt_flags & link::kRtFifo) != 0},
        {"priority", s.rt_priority},
        {"pinned", (s.rt_flags & link::kRtPinned) != 0},
        {"cpu", s.rt_cpu},
        {"memory_locked", (s.rt_flags & link::kRtMemoryLocked) != 0},
        {"lag_ms", s.lag_ms}}}};
}

/// "real time: SCHED_FIFO 80, CPU 1, memory locked" or what is missing, loudly.
std::string realtimeLine(const link::Status& s) {
  if ((s.rt_flags & link::kRtAll) == link::kRtAll)
    return "real time: SCHED_FIFO " + std::to_string(s.rt_priority) + ", CPU " +
           std::to_string(s.rt_cpu) + ", memory locked";
  std::string line = "NOT REAL TIME:";
  if (!(s.rt_flags & link::kRtFifo)) line += " no SCHED_FIFO;";
  if (!(s.rt_flags & link::kRtPinned)) line += " not pinned;";
  if (!(s.rt_flags & link::kRtMemoryLocked)) line += " memory not locked;";
  line.pop_back();
  return line;
}

json sampleJson(const link::TelemetrySample& s) {
  const auto a3 = [](const double* v) { return json{v[0], v[1], v[2]}; };
  const auto a4 = [](const double* v) { return json{v[0], v[1], v[2], v[3]}; };
  json strategies = json::object();
  for (int k = 0; k < 3; ++k)
    strategies[std::string(distribution::strategyName(static_cast<distribution::Strategy>(k)))] = {
        {"forces", a4(s.strategy_forces[k])},
        {"null_projection", a4(s.strategy_null[k])},
        {"max_abs", s.strategy_max_abs[k]},
        {"norm2", s.strategy_norm2[k]},
        {"lambda", s.strategy_lambda[k]}};
  return {{"cycle", s.cycle},
          {"time", s.time},
          {"state", link::stateName(static_cast<link::MachineState>(s.state))},
          {"motion", link::motionName(static_cast<link::MotionKind>(s.motion))},
          {"strategy", distribution::strategyName(static_cast<distribution::Strategy>(s.strategy))},
          {"q", a4(s.q)},
          {"q_dot", a4(s.q_dot)},
          {"x_desired", a3(s.x_desired)},
          {"x", a3(s.x)},
          {"error", a3(s.error)},
          {"x_dot", a3(s.x_dot)},
          {"x_ddot", a3(s.x_ddot)},
          {"wrench", a3(s.wrench)},
          {"applied", a4(s.applied)},
          {"strategies", strategies},
          {"fk_residual", s.fk_residual},
          {"wake_latency_us", s.wake_latency_us},
          {"compute_us", s.compute_us},
          {"delta", s.delta},
          {"sigma", s.sigma},
          {"torque", {s.torque[0], s.torque[1]}},
          {"eta", {s.eta[0], s.eta[1]}},
          {"q_desired", {s.q_desired[0], s.q_desired[1]}},
          {"joint_error", {s.joint_error[0], s.joint_error[1]}},
          {"assembly_mode", s.assembly_mode}};
}

/// Sends and reports a rejection; true if accepted.
bool send(link::LinkClient& client, const link::Command& command, bool quiet = false) {
  const link::Reply r = client.request(command, std::chrono::milliseconds(2000));
  if (r.status == link::ReplyStatus::kAccepted) return true;
  if (!quiet)
    std::fprintf(stderr, "nacelle-ctl: rejected (%s): %s\n", link::reasonName(r.reason).data(),
                 r.text);
  return false;
}

/// Throws LinkError unless nacelle-rt's loop ran within the last second.
void requireResponsive(const link::LinkMonitor& rt, const std::string& name) {
  const link::RtLiveness l = rt.liveness(std::chrono::milliseconds(1000));
  if (l.fresh) return;
  char text[160];
  if (l.last_cycle_ms < 0)
    std::snprintf(text, sizeof text, "nacelle-rt '%s' is starting: no control cycle yet",
                  name.c_str());
  else
    std::snprintf(text, sizeof text,
                  "nacelle-rt '%s' (pid %d) is not responding (last cycle %.0f ms ago)",
                  name.c_str(), rt.header().rt_pid, l.last_cycle_ms);
  throw link::LinkError(text);
}

/// The state as an operator reads it: "e-stop (pressed by pid 12)", "enabled, limit recovery".
std::string stateLine(const link::Status& s) {
  std::string line(link::stateName(s.state));
  if (s.state == link::MachineState::kEstop)
    line += " (latched, pressed by pid " + std::to_string(s.estop_pid) + "; reset to leave it)";
  if (s.recovery != 0) line += ", LIMIT RECOVERY: slow jogs back inside only";
  return line;
}

/// Heartbeats until the motion `id` ends; returns the exit status.
int waitMotion(link::LinkClient& client, std::uint64_t id, bool json_output) {
  // Our slot's own record of the motion: another client's motion cannot overwrite it. Absent
  // for long only if nacelle-rt was restarted under us; then say so rather than wait.
  auto absent_since = std::chrono::steady_clock::now();
  while (true) {
    if (!client.heartbeat()) {
      std::fprintf(stderr,
                   "nacelle-ctl: this client's slot was given to another client while it was "
                   "stopped: the motion was stopped by the watchdog\n");
      return 1;
    }
    if (!client.rtAlive()) {
      std::fprintf(stderr, "nacelle-ctl: lost nacelle-rt during the motion\n");
      return 1;
    }
    const link::Status s = client.status();
    const std::optional<std::uint32_t> ended = client.motionResult(s, id);
    if (!ended) {
      if (std::chrono::steady_clock::now() - absent_since > std::chrono::seconds(2)) {
        std::fprintf(stderr,
                     "nacelle-ctl: nacelle-rt shows no motion %llu for this client for 2 s "
                     "(restarted under it?): it stopped waiting\n",
                     static_cast<unsigned long long>(id));
        return 1;
      }
    } else {
      absent_since = std::chrono::steady_clock::now();
    }
    if (ended && *ended != 0) {
      static const char* kResult[] = {"running", "done", "stopped", "faulted"};
      const char* result = kResult[std::min<std::uint32_t>(*ended, 3)];
      if (json_output)
        std::cout << nacelle::ctl::jsonText(json{{"result", result}, {"status", statusJson(s)}})
                  << '\n';
      else
        std::printf("motion %s at (%.4f, %.4f, %.4f)%s%s\n", result, s.pose[0], s.pose[1],
                    s.pose[2], s.fault[0] ? ": " : "", s.fault);
      return *ended == 1 ? 0 : 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Reads telemetry like the GUI (60 Hz) for `seconds`; exit 0 only if every sample came and
/// nacelle-rt kept running to the end.
int watchTelemetry(const link::LinkMonitor& monitor, const std::string& name, double seconds,
                   bool json_output) {
  link::TelemetryReader reader = monitor.telemetry(true);
  link::TelemetrySample sample{}, first{};
  std::uint64_t count = 0, gaps = 0, previous = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  auto first_seen = start;
  std::string lost;
  while (std::chrono::steady_clock::now() < end) {
    while (reader.next(sample)) {
      if (count == 0) {
        first = sample;
        first_seen = std::chrono::steady_clock::now();
      } else if (sample.cycle != previous + 1) {
        ++gaps;
      }
      previous = sample.cycle;
      ++count;
    }
    const link::RtLiveness l = monitor.liveness(std::chrono::milliseconds(1000));
    if (!l.fresh) {
      char text[160];
      std::snprintf(text, sizeof text,
                    l.process ? "nacelle-rt '%s' stopped responding during the watch (last cycle "
                                "%.0f ms ago)"
                              : "nacelle-rt '%s' died during the watch (last cycle %.0f ms ago)",
                    name.c_str(), l.last_cycle_ms);
      lost = text;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(16));  // a 60 Hz reader, like the GUI
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - first_seen).count();
  // The RT's own clock counts periods; the wall clock shows whether it keeps up.
  const double span = count > 1 ? sample.time - first.time : 0.0;
  const json out{
      {"samples", count},
      {"gaps", gaps},
      {"missed", reader.missed()},
      {"corruptions", reader.corruptions()},
      {"first_seq", first.cycle},
      {"last_seq", sample.cycle},
      {"rate_hz", span > 0 ? static_cast<double>(count - 1) / span : 0.0},
      {"wall_rate_hz", count > 1 && wall > 0 ? static_cast<double>(count - 1) / wall : 0.0},
      {"rt_lost", lost},
      {"rt_lag_ms", lost.empty() ? monitor.status().lag_ms : 0.0},
      {"last", count ? sampleJson(sample) : json()}};
  if (json_output)
    std::cout << nacelle::ctl::jsonText(out) << '\n';
  else
    std::printf("%llu samples, %llu gaps, %.1f Hz (wall clock %.1f Hz)\n",
                static_cast<unsigned long long>(count), static_cast<unsigned long long>(gaps),
                out["rate_hz"].get<double>(), out["wall_rate_hz"].get<double>());
  if (reader.corruptions() > 0)
    std::fprintf(stderr,
                 "nacelle-ctl: the telemetry ring held values nacelle-rt cannot have written (%llu "
                 "times): another process is writing into the segment\n",
                 static_cast<unsigned long long>(reader.corruptions()));
  if (!lost.empty()) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", lost.c_str());
    return 2;
  }
  return gaps == 0 && reader.missed() == 0 && reader.corruptions() == 0 ? 0 : 1;
}

int axisIndex(const std::string& axis) {
  if (axis == "x") return 0;
  if (axis == "y") return 1;
  if (axis == "theta") return 2;
  if (axis.size() == 1 && axis[0] >= '1' && axis[0] <= '4') return 3 + (axis[0] - '1');
  throw Usage("--axis: expected x, y, theta or a drive 1-4, got '" + axis + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nacelle-ctl: command-line client of a running nacelle-rt"};
  app.set_version_flag("--version", "nacelle-ctl " NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  app.require_subcommand(1);
  std::string name = "nacelle";
  bool json_output = false;
  app.add_option("--name", name, "Instance name of nacelle-rt")->default_val("nacelle");
  app.add_flag("--json", json_output, "Print one JSON object");

  auto* status = app.add_subcommand("status", "State, fault, strategy and timing");
  bool recovery = false;
  auto* enable = app.add_subcommand("enable", "Enable the drives and hold position");
  enable->add_flag("--recovery", recovery,
                   "Beyond a soft limit: enable for slow jogs back inside only (override limits)");
  auto* disable =
      app.add_subcommand("disable", "Disable the drives (a controlled stop first if moving)");
  auto* estop = app.add_subcommand(
      "estop",
      "Emergency stop: controlled stop at maximum deceleration, then drives off; latched until "
      "reset. Needs no client slot.");
  auto* reset = app.add_subcommand("reset", "Clear a latched fault or e-stop; the drives stay off");
  auto* abort = app.add_subcommand("abort", "Stop the motion under way and hold");

  std::string pose_text, profile = "sine-ramp";
  double duration = 0.0;
  auto* move = app.add_subcommand("move", "Move the nacelle to a pose; returns when the move ends");
  move->add_option("--pose", pose_text, "Goal X,Y,THETA (m, m, rad); DexTAR: X,Y")->required();
  move->add_option("--duration", duration, "Move time (s)")->required();
  move->add_option("--profile", profile, "sine-ramp, cycloidal or quintic")
      ->default_val("sine-ramp");

  std::string preset_name;
  auto* preset = app.add_subcommand(
      "preset", "Run a preset move: archi-paper, archi-paper-return or dextar-crossing");
  preset->add_option("preset", preset_name, "Preset name")->required();

  std::string axis = "x";
  double velocity = 0.0, jog_time = 1.0;
  auto* jog =
      app.add_subcommand("jog", "Jog an axis at a velocity for a time, refreshing the dead-man");
  jog->add_option("--axis", axis, "x, y, theta, or drive 1-4 (DexTAR: x, y, motor 1-2)")
      ->required();
  jog->add_option("--velocity", velocity, "m/s or rad/s")->required();
  jog->add_option("--time", jog_time, "Seconds to jog")->default_val(1.0);

  std::string strategy_name;
  double blend = 0.05;
  auto* strategy = app.add_subcommand("strategy", "Select the force-distribution strategy");
  strategy->add_option("strategy", strategy_name, "two-arm, min-2 or min-inf")->required();
  strategy->add_option("--blend", blend, "Blend time (s)")->default_val(0.05);

  std::string preload_text;
  auto* preload = app.add_subcommand("preload", "Set the two-arm compression preload (N)");
  preload->add_option("newtons", preload_text, "Preload (N)")->required();

  std::string compare_preset;
  auto* compare = app.add_subcommand(
      "compare", "Run one move once per strategy, back to the start between runs; print the table");
  compare->add_option("--preset", compare_preset, "archi-paper or archi-paper-return");
  compare->add_option("--pose", pose_text,
                      "Goal X,Y,THETA of the compared move (instead of a preset)");
  compare->add_option("--duration", duration, "Move time (s) with --pose");
  compare->add_option("--profile", profile, "sine-ramp, cycloidal or quintic")
      ->default_val("sine-ramp");

  std::string eta_text;
  auto* eta = app.add_subcommand("eta", "DexTAR: set the overconstraint eta of eq. 12 (N*m)");
  eta->add_option("values", eta_text, "E1,E2 (0,0 cancels it)")->required();
  std::string blend_text;
  auto* model_blend =
      app.add_subcommand("blend", "DexTAR: set the multi-model blend: epsilon,alpha");
  model_blend->add_option("values", blend_text, "EPSILON,ALPHA")->required();

  nacelle::ctl::ProgramOptions program_options;
  CLI::App *program_check = nullptr, *program_run = nullptr;
  nacelle::ctl::addProgramCommand(app, program_options, program_check, program_run);

  double watch_time = 1.0;
  auto* watch = app.add_subcommand("watch", "Read telemetry for a while and report what came");
  watch->add_option("--duration", watch_time, "Seconds to watch")->default_val(1.0);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);  // the version on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }

  try {
    // Readers and the e-stop take no client slot: they work with every slot taken.
    if (status->parsed()) {
      const link::LinkMonitor monitor(name);
      requireResponsive(monitor, name);
      const link::Status s = monitor.status();
      if (json_output) {
        json j = statusJson(s);
        j["robot"] = monitor.header().robot == link::RobotKind::kDextar ? "dextar" : "archi";
        std::cout << nacelle::ctl::jsonText(j) << '\n';
      } else {
        if (monitor.header().robot == link::RobotKind::kDextar)
          std::printf(
              "%s (%s), DexTAR at (%.4f, %.4f), assembly mode %+d, eps %.3f, alpha %.1f, "
              "eta (%.2f, %.2f)%s%s\n",
              stateLine(s).c_str(), link::motionName(s.motion).data(), s.pose[0], s.pose[1],
              s.assembly_mode, s.epsilon, s.alpha, s.eta[0], s.eta[1],
              s.fault[0] ? "; fault: " : "", s.fault);
        else
          std::printf(
              "%s (%s), strategy %s, pose (%.4f, %.4f, %.4f)%s%s\n", stateLine(s).c_str(),
              link::motionName(s.motion).data(),
              distribution::strategyName(static_cast<distribution::Strategy>(s.strategy)).data(),
              s.pose[0], s.pose[1], s.pose[2], s.fault[0] ? "; fault: " : "", s.fault);
        std::printf(
            "wake-up latency p50 %.1f µs, p99 %.1f µs, max %.1f µs; compute p99 %.1f µs; %llu "
            "overruns; lag behind wall clock %.1f ms\n",
            s.wake_latency.p50, s.wake_latency.p99, s.wake_latency.max, s.compute.p99,
            static_cast<unsigned long long>(s.overruns), s.lag_ms);
        std::printf("%s\n", realtimeLine(s).c_str());
      }
      return 0;
    }
    if (estop->parsed()) {
      link::LinkMonitor monitor(name, link::Access::kReadWrite);
      monitor.requestEstop();
      // Written: nacelle-rt acts on it in the next cycle it runs. Report what it did.
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
      while (std::chrono::steady_clock::now() < end) {
        link::Status s{};
        try {
          s = monitor.status();
        } catch (const link::LinkError&) {
          continue;
        }
        if (s.state == link::MachineState::kEstop && s.estop_pid == ::getpid()) {
          if (json_output)
            std::cout << nacelle::ctl::jsonText(
                             json{{"estop", true}, {"cycle", s.cycle}, {"status", statusJson(s)}})
                      << '\n';
          else
            std::printf("E-STOP latched in cycle %llu (%s); reset to leave it\n",
                        static_cast<unsigned long long>(s.cycle),
                        s.motion == link::MotionKind::kStop ? "stopping" : "drives off");
          return 0;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      const link::RtLiveness l = monitor.liveness(std::chrono::milliseconds(1000));
      std::fprintf(stderr,
                   "nacelle-ctl: e-stop requested, but nacelle-rt did not confirm it within 1 s "
                   "(last cycle %.0f ms ago): it acts on it in the first cycle it runs\n",
                   l.last_cycle_ms);
      return 1;
    }
    if (disable->parsed()) {
      // Like the e-stop, through the header's word: no slot needed, so it works when every
      // slot is held (by frozen processes, say). Then it waits for the drives to be off.
      link::LinkMonitor monitor(name, link::Access::kReadWrite);
      requireResponsive(monitor, name);
      monitor.requestDisable();
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(3000);
      link::Status s{};
      while (std::chrono::steady_clock::now() < end) {
        s = monitor.status();
        const bool on = s.state == link::MachineState::kEnabled ||
                        s.state == link::MachineState::kMoving ||
                        s.state == link::MachineState::kStopping;
        if (!on && (s.state != link::MachineState::kEstop || s.motion != link::MotionKind::kStop)) {
          if (json_output)
            std::cout << nacelle::ctl::jsonText(json{{"disabled", true}, {"status", statusJson(s)}})
                      << '\n';
          else
            std::printf("drives off: %s\n", stateLine(s).c_str());
          return 0;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      std::fprintf(stderr,
                   "nacelle-ctl: disable requested, but the drives were still on after 3 s "
                   "(%s)\n",
                   stateLine(s).c_str());
      return 1;
    }
    if (program_check->parsed())
      return nacelle::ctl::checkProgram(name, program_options, json_output);
    if (program_run->parsed()) return nacelle::ctl::runProgram(name, program_options, json_output);
    if (watch->parsed()) {
      if (!std::isfinite(watch_time) || watch_time <= 0 || watch_time > 3600)
        throw Usage("--duration: expected (0, 3600] s");
      const link::LinkMonitor monitor(name);
      requireResponsive(monitor, name);
      return watchTelemetry(monitor, name, watch_time, json_output);
    }

    link::LinkClient client(name);
    link::Command c{};
    const bool archi = client.header().robot == link::RobotKind::kArchi;
    const auto simple = [&](link::CommandType type) {
      c.type = type;
      return send(client, c) ? 0 : 1;
    };
    if (enable->parsed())
      return simple(recovery ? link::CommandType::kEnableRecovery : link::CommandType::kEnable);
    if (reset->parsed()) return simple(link::CommandType::kReset);
    if (abort->parsed()) return simple(link::CommandType::kAbort);
    if (move->parsed() || preset->parsed()) {
      if (move->parsed()) {
        const bool planar = std::count(pose_text.begin(), pose_text.end(), ',') == 1;
        if (planar && archi)
          throw Usage("--pose: ARCHI needs X,Y,THETA (m, m, rad), got '" + pose_text + "'");
        auto p = parseNumbers(pose_text, planar ? 2 : 3, "--pose");
        if (planar) p.push_back(0.0);
        const auto kind = trajectory::parseProfile(profile);
        if (!kind)
          throw Usage("--profile: expected sine-ramp, cycloidal or quintic, got '" + profile + "'");
        if (!std::isfinite(duration)) throw Usage("--duration: not a finite number");
        c.type = link::CommandType::kMoveTo;
        for (int i = 0; i < 3; ++i) c.pose[i] = p[static_cast<std::size_t>(i)];
        c.duration = duration;
        c.profile = static_cast<std::int32_t>(*kind);
      } else {
        c.type = link::CommandType::kRunPreset;
        if (preset_name == "archi-paper")
          c.preset = 0;
        else if (preset_name == "archi-paper-return")
          c.preset = 1;
        else if (preset_name == "dextar-crossing")
          c.preset = 2;
        else
          throw Usage("preset: expected archi-paper, archi-paper-return or dextar-crossing, got '" +
                      preset_name + "'");
      }
      const std::uint64_t id = client.send(c);
      // nacelle-rt checks the whole path before it answers (at most about a second); a check
      // whose client has gone is cancelled, so waiting here is what keeps the move ours.
      auto r = client.waitReply(id, std::chrono::milliseconds(1000));
      if (!r) {
        if (!json_output) std::fprintf(stderr, "nacelle-ctl: nacelle-rt is checking the move...\n");
        r = client.waitReply(id, std::chrono::milliseconds(9000));
      }
      if (!r) {
        requireResponsive(client, name);
        throw link::LinkError("no reply from nacelle-rt within 10 s");
      }
      if (r->status != link::ReplyStatus::kAccepted) {
        std::fprintf(stderr, "nacelle-ctl: rejected (%s): %s\n", link::reasonName(r->reason).data(),
                     r->text);
        return 1;
      }
      return waitMotion(client, id, json_output);
    }
    // DexTAR's two-number settings: η into c.eta, (ε, α) into c.gains.
    const auto pair = [&](link::CommandType type, const std::string& text, const char* what,
                          double* field) {
      const auto v = parseNumbers(text, 2, what);
      c.type = type;
      field[0] = v[0];
      field[1] = v[1];
      return send(client, c) ? 0 : 1;
    };
    if (eta->parsed()) return pair(link::CommandType::kSetOverconstraint, eta_text, "eta", c.eta);
    if (model_blend->parsed())
      return pair(link::CommandType::kSetBlend, blend_text, "blend", c.gains);
    if (jog->parsed()) {
      c.type = link::CommandType::kJog;
      c.axis = axisIndex(axis);
      c.velocity = velocity;
      if (!std::isfinite(jog_time) || jog_time < 0 || jog_time > 600)
        throw Usage("--time: expected 0 to 600 s");
      if (!send(client, c)) return 1;
      // Refreshes never start a jog: one that the dead-man stopped stays stopped.
      c.flags = link::kJogContinue;
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(jog_time);
      while (std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (!send(client, c)) return 1;  // the refresh the dead-man waits for; says why it ended
      }
      c.velocity = 0.0;
      send(client, c, true);
      // Wait for the ramp down to end in hold.
      for (int i = 0; i < 200 && client.status().state == link::MachineState::kMoving; ++i) {
        client.heartbeat();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      const link::Status s = client.status();
      std::printf("%s at (%.4f, %.4f, %.4f)\n", stateLine(s).c_str(), s.pose[0], s.pose[1],
                  s.pose[2]);
      return s.state == link::MachineState::kEnabled ? 0 : 1;
    }
    if (strategy->parsed()) {
      const auto s = distribution::parseStrategy(strategy_name);
      if (!s)
        throw Usage("strategy: expected two-arm, min-2 or min-inf, got '" + strategy_name + "'");
      c.type = link::CommandType::kSetStrategy;
      c.strategy = static_cast<std::int32_t>(*s);
      c.blend_time = blend;
      return send(client, c) ? 0 : 1;
    }
    if (preload->parsed()) {
      c.type = link::CommandType::kSetPreload;
      c.preload = parseNumbers(preload_text, 1, "preload")[0];
      return send(client, c) ? 0 : 1;
    }
    if (compare->parsed()) {
      c.type = link::CommandType::kCompare;
      if (!compare_preset.empty()) {
        if (compare_preset == "archi-paper")
          c.preset = 0;
        else if (compare_preset == "archi-paper-return")
          c.preset = 1;
        else
          throw Usage("--preset: expected archi-paper or archi-paper-return, got '" +
                      compare_preset + "'");
      } else {
        if (pose_text.empty()) throw Usage("compare: give --preset, or --pose and --duration");
        const bool planar = std::count(pose_text.begin(), pose_text.end(), ',') == 1;
        auto p = parseNumbers(pose_text, planar ? 2 : 3, "--pose");
        if (planar) p.push_back(0.0);
        const auto kind = trajectory::parseProfile(profile);
        if (!kind)
          throw Usage("--profile: expected sine-ramp, cycloidal or quintic, got '" + profile + "'");
        c.preset = -1;
        for (int i = 0; i < 3; ++i) c.pose[i] = p[static_cast<std::size_t>(i)];
        c.duration = duration;
        c.profile = static_cast<std::int32_t>(*kind);
      }
      const std::uint64_t id = client.send(c);
      const auto r = client.waitReply(id, std::chrono::milliseconds(2000));
      if (!r) throw link::LinkError("no reply from nacelle-rt");
      if (r->status != link::ReplyStatus::kAccepted) {
        std::fprintf(stderr, "nacelle-ctl: rejected (%s): %s\n", link::reasonName(r->reason).data(),
                     r->text);
        return 1;
      }
      link::Status s{};
      std::uint32_t reported = 0;
      while (true) {  // heartbeat: every move of the comparison is ours
        client.heartbeat();
        if (!client.rtAlive()) throw link::LinkError("lost nacelle-rt during the comparison");
        s = client.status();
        if (s.comparison_id == id && s.comparison_runs_done > reported && !json_output) {
          reported = s.comparison_runs_done;
          std::fprintf(stderr, "run %u of 3 done\n", reported);
        }
        if (s.comparison_id == id && (s.comparison_state == link::ComparisonState::kDone ||
                                      s.comparison_state == link::ComparisonState::kFailed))
          break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (s.comparison_state == link::ComparisonState::kFailed) {
        std::fprintf(stderr, "nacelle-ctl: comparison failed: %s\n", s.comparison_text);
        return 1;
      }
      json strategies = json::object();
      for (const link::ComparisonRun& run : s.comparison) {
        strategies[std::string(distribution::strategyName(static_cast<distribution::Strategy>(
            run.strategy)))] = {{"peak_force", run.peak_force},
                                {"peak_force_per_drive",
                                 {run.peak_force_per_drive[0], run.peak_force_per_drive[1],
                                  run.peak_force_per_drive[2], run.peak_force_per_drive[3]}},
                                {"rms_force", run.rms_force},
                                {"max_error_xy_mm", run.max_error_xy_mm},
                                {"max_error_theta_deg", run.max_error_theta_deg},
                                {"peak_speed", run.peak_speed},
                                {"peak_accel_g", run.peak_accel_g},
                                {"peak_drive_speed", run.peak_drive_speed},
                                {"peak_null_projection", run.peak_null_projection},
                                {"samples", run.samples}};
      }
      const double back = std::hypot(s.comparison_end[0] - s.comparison_start[0],
                                     s.comparison_end[1] - s.comparison_start[1]);
      const json out{
          {"strategies", strategies},
          {"start", {s.comparison_start[0], s.comparison_start[1], s.comparison_start[2]}},
          {"end", {s.comparison_end[0], s.comparison_end[1], s.comparison_end[2]}},
          {"returned_to_start",
           back < 1e-4 && std::abs(s.comparison_end[2] - s.comparison_start[2]) < 1e-3}};
      if (json_output) {
        std::cout << nacelle::ctl::jsonText(out) << '\n';
      } else {
        const double reference = s.comparison[1].peak_force;
        std::printf("%-9s %10s %8s %9s %9s %9s %11s\n", "strategy", "peak |F|", "vs min-2", "rms F",
                    "err xy", "err θ", "margin 750");
        for (const link::ComparisonRun& run : s.comparison)
          std::printf(
              "%-9s %8.1f N %+7.1f%% %7.1f N %6.3f mm %6.3f ° %9.1f N\n",
              distribution::strategyName(static_cast<distribution::Strategy>(run.strategy)).data(),
              run.peak_force, 100.0 * (run.peak_force / reference - 1.0), run.rms_force,
              run.max_error_xy_mm, run.max_error_theta_deg, 750.0 - run.peak_force);
        std::printf(
            "paper:    two-arm 152 N (+8 %%), min-2 141 N (reference), min-inf 120 N (-15 %%)\n");
      }
      return 0;
    }
  } catch (const Usage& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  } catch (const link::LinkError& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }
  return 2;
}
