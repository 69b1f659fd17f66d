// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/output.hpp"

#include <cmath>

#include "link/link_names.hpp"

namespace nacelle::ctl {

using nlohmann::json;

json statusJson(const link::Status& s) {
  return {
      {"state", link::stateName(s.state)},
      {"motion", link::motionName(s.motion)},
      {"fault", s.fault},
      {"cycle", s.cycle},
      {"time", s.time},
      {"pose", {s.pose[0], s.pose[1], s.pose[2]}},
      {"gains", {{"natural_frequency", s.natural_frequency}, {"damping_ratio", s.damping_ratio}}},
      {"wake_latency_us",
       {{"p50", s.wake_latency.p50}, {"p99", s.wake_latency.p99}, {"max", s.wake_latency.max}}},
      {"compute_us", {{"p50", s.compute.p50}, {"p99", s.compute.p99}, {"max", s.compute.max}}},
      {"overruns", s.overruns},
      {"motion_owner", s.motion_owner},
      {"estop_pid", s.estop_pid},
      {"estop_source", link::estopSourceText(s)},
      {"commissioning", s.commissioning},
      {"homed", s.homed != 0},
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

json channelsJson(const link::TelemetrySample& s, const std::vector<link::ChannelInfo>& table,
                  bool settings_only) {
  json out = json::object();
  for (std::size_t i = 0; i < table.size(); ++i)
    if (!settings_only || table[i].kind == link::ChannelKind::kSetting)
      out[table[i].name] = std::isfinite(s.channels[i]) ? json(s.channels[i]) : json();
  return out;
}

std::string stateLine(const link::Status& s) {
  std::string line(link::stateName(s.state));
  if (s.state == link::MachineState::kEstop)
    line += " (latched by " + link::estopSourceText(s) + "; reset to leave it)";
  if (s.recovery != 0) line += ", LIMIT RECOVERY: slow jogs back inside only";
  if (s.homed == 0) line += ", NOT HOMED: slow drive jogs only, then home (nacelle-ctl home)";
  if (s.commissioning > 0.0)
    line += ", COMMISSIONING: " + std::to_string(static_cast<int>(100.0 * s.commissioning + 0.5)) +
            " % of the force and speed limits, jogs only";
  return line;
}

}  // namespace nacelle::ctl
