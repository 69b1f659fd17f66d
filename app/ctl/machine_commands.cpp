// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/machine_commands.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "ctl/arguments.hpp"
#include "ctl/link_requests.hpp"
#include "ctl/output.hpp"
#include "link/link_client.hpp"

namespace nacelle::ctl {
namespace {

using nlohmann::json;

/// A command with no arguments, sent through a client slot.
int sendPlain(const GlobalOptions& g, link::CommandType type) {
  link::LinkClient client(g.name);
  link::Command c{};
  c.type = type;
  return send(client, c) ? 0 : 1;
}

/// The segment looked wrong to the emergency attach: said, and the word is written anyway.
void reportDoubts(const link::LinkMonitor& monitor, const char* what) {
  if (!monitor.doubts().empty())
    std::fprintf(stderr, "nacelle-ctl: warning: %s; the %s is written all the same\n",
                 monitor.doubts().c_str(), what);
}

/// The status, or nothing while the block cannot be read (scribbled): the caller retries.
std::optional<link::Status> tryStatus(const link::LinkMonitor& monitor) {
  try {
    return monitor.status();
  } catch (const link::LinkError&) {
    return std::nullopt;
  }
}

int pressEstop(const GlobalOptions& g) {
  // Emergency access: a scribbled magic, a re-moded file, must not keep the e-stop out.
  link::LinkMonitor monitor(g.name, link::Access::kEmergency);
  reportDoubts(monitor, "e-stop");
  const std::uint64_t request = monitor.requestEstop();
  // Written: nacelle-rt acts on it in the next cycle it runs. Confirmed once its status says
  // it acted on this request (or a later one, whoever made it): eight presses at once are
  // eight confirmations.
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
  while (std::chrono::steady_clock::now() < end) {
    const std::optional<link::Status> s = tryStatus(monitor);
    if (s && s->estop_requests_seen >= request) {
      if (g.json_output)
        std::cout << jsonText(
                         json{{"estop", true}, {"cycle", s->cycle}, {"status", statusJson(*s)}})
                  << '\n';
      else
        std::printf("E-STOP latched in cycle %llu (%s); reset to leave it\n",
                    static_cast<unsigned long long>(s->cycle),
                    s->motion == link::MotionKind::kStop ? "stopping" : "drives off");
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

/// Asks for the drives off, then waits until they are.
int disableDrives(const GlobalOptions& g) {
  link::LinkMonitor monitor(g.name, link::Access::kEmergency);
  reportDoubts(monitor, "disable");
  monitor.requestDisable();
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(3000);
  link::Status last{};
  bool read_any = false;
  while (std::chrono::steady_clock::now() < end) {
    const std::optional<link::Status> s = tryStatus(monitor);
    if (s) {
      last = *s;
      read_any = true;
      const bool on = s->state == link::MachineState::kEnabled ||
                      s->state == link::MachineState::kMoving ||
                      s->state == link::MachineState::kStopping;
      if (!on && (s->state != link::MachineState::kEstop || s->motion != link::MotionKind::kStop)) {
        if (g.json_output)
          std::cout << jsonText(json{{"disabled", true}, {"status", statusJson(*s)}}) << '\n';
        else
          std::printf("drives off: %s\n", stateLine(*s).c_str());
        return 0;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!read_any) {
    const link::RtLiveness l = monitor.liveness(std::chrono::milliseconds(1000));
    std::fprintf(stderr,
                 "nacelle-ctl: disable requested, but its status could not be read for 3 s "
                 "(last cycle %.0f ms ago)\n",
                 l.last_cycle_ms);
    return 1;
  }
  std::fprintf(stderr,
               "nacelle-ctl: disable requested, but the drives were still on after 3 s "
               "(%s)\n",
               stateLine(last).c_str());
  return 1;
}

/// Switch homing: a motion the machine runs a motor at a time; followed to its end (this
/// client heartbeats meanwhile, or the watchdog stops it), then until the status says homed.
int homeOnSwitches(link::LinkClient& client) {
  link::Command c{};
  c.type = link::CommandType::kHome;
  c.flags = 1;
  const std::uint64_t id = client.send(c);
  const std::optional<link::Reply> r = client.waitReply(id, std::chrono::milliseconds(2000));
  if (!r) throw link::LinkError("no reply from nacelle-rt within 2000 ms");
  if (r->status != link::ReplyStatus::kAccepted) {
    reportRejection(*r);
    return 1;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < end) {
    client.heartbeat();
    const link::Status s = client.status();
    const std::optional<std::uint32_t> ended = client.motionResult(s, id);
    if (ended && *ended != link::MotionResult::kRunning &&
        (*ended != link::MotionResult::kDone || s.homed == 1)) {
      if (*ended == link::MotionResult::kDone) {
        std::printf("homed on the switches at (%.4f, %.4f)\n", s.pose[0], s.pose[1]);
        return 0;
      }
      std::fprintf(stderr, "nacelle-ctl: switch homing did not end: %s\n",
                   s.fault[0] ? s.fault : "stopped");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "nacelle-ctl: switch homing took over 120 s\n");
  return 1;
}

}  // namespace

void addMachineCommands(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto recovery = std::make_shared<bool>(false);
  CLI::App* enable = app.add_subcommand("enable", "Enable the drives and hold position");
  enable->add_flag("--recovery", *recovery,
                   "Beyond a soft limit: enable for slow jogs back inside only (override limits)");
  commands.push_back({enable, [&global, recovery] {
                        return sendPlain(global, *recovery ? link::CommandType::kEnableRecovery
                                                           : link::CommandType::kEnable);
                      }});

  CLI::App* disable =
      app.add_subcommand("disable", "Disable the drives (a controlled stop first if moving)");
  commands.push_back({disable, [&global] { return disableDrives(global); }});

  CLI::App* estop = app.add_subcommand(
      "estop",
      "Emergency stop: controlled stop at maximum deceleration, then drives off; latched until "
      "reset. Needs no client slot.");
  commands.push_back({estop, [&global] { return pressEstop(global); }});

  CLI::App* reset =
      app.add_subcommand("reset", "Clear a latched fault or e-stop; the drives stay off");
  commands.push_back({reset, [&global] { return sendPlain(global, link::CommandType::kReset); }});

  const auto mode = std::make_shared<std::string>();
  CLI::App* commissioning = app.add_subcommand(
      "commissioning",
      "on: the force (torque) limit and jog speeds scaled down (the config's "
      "hardware.commissioning, else 10 %), jogs only; off: full limits. At rest only.");
  commissioning->add_option("mode", *mode, "on or off")
      ->required()
      ->check(CLI::IsMember({"on", "off"}));
  commands.push_back({commissioning, [&global, mode] {
                        link::LinkClient client(global.name);
                        link::Command c{};
                        c.type = link::CommandType::kCommissioning;
                        c.flags = *mode == "on" ? 1 : 0;
                        return send(client, c) ? 0 : 1;
                      }});

  const auto home_pose = std::make_shared<std::string>();
  const auto by_switches = std::make_shared<bool>(false);
  CLI::App* home = app.add_subcommand(
      "home",
      "Home by reference pose (hardware.homing: reference-pose), drives off: the robot rests at "
      "the fixture pose given; its drive offsets follow from it");
  home->add_option("--pose", *home_pose, "The fixture pose: X,Y,THETA (DexTAR X,Y)");
  home->add_flag("--switches", *by_switches,
                 "Home on the motors' switches (hardware.homing: switches; DexTAR), drives "
                 "enabled: a motor at a time, returns once homed");
  commands.push_back({home, [&global, home_pose, by_switches] {
                        if (*by_switches == !home_pose->empty())
                          throw Usage("home: give --pose X,Y[,THETA] or --switches");
                        link::LinkClient client(global.name);
                        link::Command c{};
                        c.type = link::CommandType::kHome;
                        if (*by_switches) return homeOnSwitches(client);
                        const std::array<double, 3> p = parsePose(*home_pose);
                        for (int i = 0; i < 3; ++i) c.pose[i] = p[static_cast<std::size_t>(i)];
                        const link::Reply r = client.request(c, std::chrono::milliseconds(2000));
                        if (r.status != link::ReplyStatus::kAccepted) {
                          reportRejection(r);
                          return 1;
                        }
                        std::printf("%s\n", r.text);
                        return 0;
                      }});

  CLI::App* abort = app.add_subcommand("abort", "Stop the motion under way and hold");
  commands.push_back({abort, [&global] { return sendPlain(global, link::CommandType::kAbort); }});
}

}  // namespace nacelle::ctl
