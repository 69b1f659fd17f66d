// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/motion_commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "ctl/arguments.hpp"
#include "ctl/link_requests.hpp"
#include "ctl/output.hpp"
#include "link/command_names.hpp"
#include "link/link_client.hpp"
#include "link/link_names.hpp"

namespace nacelle::ctl {
namespace {

using nlohmann::json;

struct MoveOptions {
  std::string pose;
  double duration = 0.0;
  std::string profile = "sine-ramp";
};

struct JogOptions {
  std::string axis = "x";
  double velocity = 0.0;
  double seconds = 1.0;
};

/// The status once the machine no longer moves (a controlled stop has ended), at most 2 s on.
link::Status restingStatus(const link::LinkClient& client, link::Status s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while ((s.state == link::MachineState::kMoving || s.state == link::MachineState::kStopping ||
          s.motion == link::MotionKind::kStop) &&
         std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    s = client.status();
  }
  return s;
}

/// Heartbeats until the motion `id` ends; returns the exit status.
int followMotion(link::LinkClient& client, std::uint64_t id, bool json_output) {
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
    link::Status s = client.status();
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
    if (ended && *ended != link::MotionResult::kRunning) {
      const char* result = link::motionResultName(*ended).data();
      // A motion ends stopped when its stop begins: the pose to report is where the robot
      // came to rest, a stop's length later (4.3 cm on from the paper's top speed).
      if (*ended != link::MotionResult::kDone) s = restingStatus(client, s);
      if (json_output)
        std::cout << jsonText(json{{"result", result}, {"status", statusJson(s)}}) << '\n';
      else
        std::printf("motion %s at (%.4f, %.4f, %.4f)%s%s\n", result, s.pose[0], s.pose[1],
                    s.pose[2], s.fault[0] ? ": " : "", s.fault);
      return *ended == link::MotionResult::kDone ? 0 : 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Sends a move or preset, waits for nacelle-rt's check of it, then follows it to its end.
int runMotion(link::LinkClient& client, const link::Command& c, const GlobalOptions& g) {
  const std::uint64_t id = client.send(c);
  // nacelle-rt checks the whole path before it answers (at most about a second); a check
  // whose client has gone is cancelled, so waiting here is what keeps the move ours.
  auto r = client.waitReply(id, std::chrono::milliseconds(1000));
  if (!r) {
    if (!g.json_output) std::fprintf(stderr, "nacelle-ctl: nacelle-rt is checking the move...\n");
    r = client.waitReply(id, std::chrono::milliseconds(9000));
  }
  if (!r) {
    requireResponsive(client, g.name);
    throw link::LinkError("no reply from nacelle-rt within 10 s");
  }
  if (r->status != link::ReplyStatus::kAccepted) {
    reportRejection(*r);
    return 1;
  }
  return followMotion(client, id, g.json_output);
}

int moveTo(const GlobalOptions& g, const MoveOptions& o) {
  link::LinkClient client(g.name);
  const bool archi = client.robotName() == "archi";
  if (isPlanarPose(o.pose) && archi)
    throw Usage("--pose: ARCHI needs X,Y,THETA (m, m, rad), got '" + o.pose + "'");
  const std::array<double, 3> p = parsePose(o.pose);
  const trajectory::ProfileKind kind = parseProfileArgument(o.profile);
  if (!std::isfinite(o.duration)) throw Usage("--duration: not a finite number");
  link::Command c{};
  c.type = link::CommandType::kMoveTo;
  for (int i = 0; i < 3; ++i) c.pose[i] = p[static_cast<std::size_t>(i)];
  c.duration = o.duration;
  c.profile = static_cast<std::int32_t>(kind);
  return runMotion(client, c, g);
}

int runPreset(const GlobalOptions& g, const std::string& name) {
  link::LinkClient client(g.name);
  // The robot knows its presets (and its refusal names them); a name no field holds is ours.
  if (name.empty() || name.size() >= link::kChannelNameSize)
    throw Usage("preset: '" + name +
                "' is no preset's name (archi-paper, archi-paper-return, "
                "dextar-crossing)");
  link::Command c = link::presetCommand(name);
  return runMotion(client, c, g);
}

int axisIndex(const std::string& axis) {
  if (axis == "x") return 0;
  if (axis == "y") return 1;
  if (axis == "theta") return 2;
  if (axis.size() == 1 && axis[0] >= '1' && axis[0] <= '4') return 3 + (axis[0] - '1');
  throw Usage("--axis: expected x, y, theta or a drive 1-4, got '" + axis + "'");
}

int jogAxis(const GlobalOptions& g, const JogOptions& o) {
  link::LinkClient client(g.name);
  link::Command c{};
  c.type = link::CommandType::kJog;
  c.axis = axisIndex(o.axis);
  c.velocity = o.velocity;
  if (!std::isfinite(o.seconds) || o.seconds < 0 || o.seconds > 600)
    throw Usage("--time: expected 0 to 600 s");
  const link::Reply started = client.request(c, std::chrono::milliseconds(2000));
  if (started.status != link::ReplyStatus::kAccepted) {
    reportRejection(started);
    return 1;
  }
  // What the machine made of it (a speed clamped by recovery, commissioning, not homed).
  if (started.text[0] != '\0') std::fprintf(stderr, "nacelle-ctl: %s\n", started.text);
  // Refreshes never start a jog: one that the dead-man stopped stays stopped.
  c.flags = link::kJogContinue;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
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
  std::printf("%s at (%.4f, %.4f, %.4f)\n", stateLine(s).c_str(), s.pose[0], s.pose[1], s.pose[2]);
  return s.state == link::MachineState::kEnabled ? 0 : 1;
}

}  // namespace

void addMotionCommands(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto m = std::make_shared<MoveOptions>();
  CLI::App* move_command =
      app.add_subcommand("move", "Move the nacelle to a pose; returns when the move ends");
  move_command->add_option("--pose", m->pose, "Goal X,Y,THETA (m, m, rad); DexTAR: X,Y")
      ->required();
  move_command->add_option("--duration", m->duration, "Move time (s)")->required();
  move_command->add_option("--profile", m->profile, "sine-ramp, cycloidal or quintic")
      ->default_val("sine-ramp");
  commands.push_back({move_command, [&global, m] { return moveTo(global, *m); }});

  const auto preset_name = std::make_shared<std::string>();
  CLI::App* preset = app.add_subcommand(
      "preset", "Run a preset move: archi-paper, archi-paper-return or dextar-crossing");
  preset->add_option("preset", *preset_name, "Preset name")->required();
  commands.push_back({preset, [&global, preset_name] { return runPreset(global, *preset_name); }});

  const auto j = std::make_shared<JogOptions>();
  CLI::App* jog_command =
      app.add_subcommand("jog", "Jog an axis at a velocity for a time, refreshing the dead-man");
  jog_command->add_option("--axis", j->axis, "x, y, theta, or drive 1-4 (DexTAR: x, y, motor 1-2)")
      ->required();
  jog_command->add_option("--velocity", j->velocity, "m/s or rad/s")->required();
  jog_command->add_option("--time", j->seconds, "Seconds to jog")->default_val(1.0);
  commands.push_back({jog_command, [&global, j] { return jogAxis(global, *j); }});
}

}  // namespace nacelle::ctl
