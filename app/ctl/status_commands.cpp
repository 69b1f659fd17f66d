// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/status_commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "ctl/link_requests.hpp"
#include "ctl/output.hpp"
#include "distribution/force_distribution.hpp"
#include "link/link_client.hpp"

namespace nacelle::ctl {
namespace {

using nlohmann::json;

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

/// A strategy channel's value as its name ("min-inf"), "?" if it is none.
std::string strategyText(double value) {
  if (!(value >= 0.0 && value <= 2.0)) return "?";
  return std::string(distribution::strategyName(static_cast<distribution::Strategy>(value)));
}

int printStatus(const GlobalOptions& g) {
  const link::LinkMonitor monitor(g.name);
  requireResponsive(monitor, g.name);
  const link::Status s = monitor.status();
  link::TelemetrySample latest{};
  const bool have_latest = monitor.latestSample(latest);
  const std::vector<link::ChannelInfo> table = monitor.channels();
  const auto value = [&](std::string_view name) {
    const int i = link::channelIndex(table, name);
    return have_latest && i >= 0 ? latest.channels[i] : std::nan("");
  };
  if (g.json_output) {
    json j = statusJson(s);
    j["robot"] = monitor.robotName();
    // The robot's own: its settings, and the newest sample's every channel.
    j["settings"] = have_latest ? channelsJson(latest, table, true) : json::object();
    j["channels"] = have_latest ? channelsJson(latest, table) : json::object();
    std::cout << jsonText(j) << '\n';
    return 0;
  }
  const double mode = value("assembly_mode");
  const std::string robot = monitor.robotName();
  if (robot == "dextar")
    std::printf(
        "%s (%s), DexTAR at (%.4f, %.4f), assembly mode %+d, eps %.3f, alpha %.1f, "
        "eta (%.2f, %.2f)%s%s\n",
        stateLine(s).c_str(), link::motionName(s.motion).data(), s.pose[0], s.pose[1],
        std::abs(mode) <= 1.0 ? static_cast<int>(mode) : 0, value("epsilon"), value("alpha"),
        value("eta1"), value("eta2"), s.fault[0] ? "; fault: " : "", s.fault);
  else if (robot != "archi")
    std::printf("%s (%s), %s at (%.4f, %.4f, %.4f)%s%s\n", stateLine(s).c_str(),
                link::motionName(s.motion).data(), robot.c_str(), s.pose[0], s.pose[1], s.pose[2],
                s.fault[0] ? "; fault: " : "", s.fault);
  else
    std::printf("%s (%s), strategy %s, pose (%.4f, %.4f, %.4f)%s%s\n", stateLine(s).c_str(),
                link::motionName(s.motion).data(), strategyText(value("strategy")).c_str(),
                s.pose[0], s.pose[1], s.pose[2], s.fault[0] ? "; fault: " : "", s.fault);
  std::printf(
      "wake-up latency p50 %.1f µs, p99 %.1f µs, max %.1f µs; compute p99 %.1f µs; %llu "
      "overruns; lag behind wall clock %.1f ms\n",
      s.wake_latency.p50, s.wake_latency.p99, s.wake_latency.max, s.compute.p99,
      static_cast<unsigned long long>(s.overruns), s.lag_ms);
  std::printf("%s\n", realtimeLine(s).c_str());
  return 0;
}

/// What every robot's sample has, then its channels by name (the robot's own quantities).
json sampleJson(const link::TelemetrySample& s, const std::vector<link::ChannelInfo>& table) {
  return {{"cycle", s.cycle},
          {"time", s.time},
          {"state", link::stateName(static_cast<link::MachineState>(s.state))},
          {"motion", link::motionName(static_cast<link::MotionKind>(s.motion))},
          {"wake_latency_us", s.wake_latency_us},
          {"compute_us", s.compute_us},
          {"excitation_period", s.excitation_period},
          {"channels", channelsJson(s, table)}};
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
      {"last", count ? sampleJson(sample, monitor.channels()) : json()}};
  if (json_output)
    std::cout << jsonText(out) << '\n';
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

}  // namespace

void addStatusCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  CLI::App* status = app.add_subcommand("status", "State, fault, strategy and timing");
  commands.push_back({status, [&global] { return printStatus(global); }});
}

void addWatchCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto seconds = std::make_shared<double>(1.0);
  CLI::App* watch = app.add_subcommand("watch", "Read telemetry for a while and report what came");
  watch->add_option("--duration", *seconds, "Seconds to watch")->default_val(1.0);
  commands.push_back({watch, [&global, seconds] {
                        if (!std::isfinite(*seconds) || *seconds <= 0 || *seconds > 3600)
                          throw Usage("--duration: expected (0, 3600] s");
                        const link::LinkMonitor monitor(global.name);
                        requireResponsive(monitor, global.name);
                        return watchTelemetry(monitor, global.name, *seconds, global.json_output);
                      }});
}

}  // namespace nacelle::ctl
