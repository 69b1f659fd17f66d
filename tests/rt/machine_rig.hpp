#pragma once
// An ArchiMachine on virtual time over a Segment in ordinary memory, with one client slot
// claimed by the test: the state machine exercised cycle by cycle, deterministically.

#include <memory>
#include <optional>

#include <unistd.h>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "drives/simulated_archi_drives.hpp"
#include "machine/archi_machine.hpp"

namespace nacelle::testing {

class MachineRig {
 public:
  static constexpr int kClient = 0;

  explicit MachineRig(const archi::Pose& home = archi::Pose(0.95, -0.5, std::numbers::pi / 2))
      : config_(config::loadArchiConfig(config::defaultRobotConfig("archi"))),
        segment_(std::make_unique<link::Segment>()),
        drives_(config_.model, config_.plant, 1.0 / config_.control.rate, home),
        machine_(config_, machine::MachineSettings{}, *segment_, drives_) {
    link::ClientSlot& slot = segment_->clients[kClient];
    slot.pid = ::getpid();
    slot.generation = 1;
    slot.heartbeat_ns = now_ns_;
  }

  /// Runs `n` cycles; the client heartbeats each cycle unless `silent`.
  void run(int n = 1) {
    for (int i = 0; i < n; ++i) {
      if (!silent) segment_->clients[kClient].heartbeat_ns = now_ns_;
      machine_.cycle(now_ns_, machine::CycleTiming{});
      now_ns_ += period_ns();
    }
  }

  std::uint64_t send(link::Command c, std::uint32_t generation = 1) {
    c.id = (static_cast<std::uint64_t>(generation) << 32) | next_id_++;
    segment_->clients[kClient].commands.push(c);
    return c.id;
  }

  /// The reply to `id`, running cycles until it comes (at most `max_cycles`).
  std::optional<link::Reply> reply(std::uint64_t id, int max_cycles = 2000) {
    link::Reply r;
    for (int i = 0; i < max_cycles; ++i) {
      while (segment_->clients[kClient].replies.pop(r))
        if (r.command_id == id) return r;
      run();
    }
    return std::nullopt;
  }

  link::Reply request(const link::Command& c) { return *reply(send(c)); }

  link::Status status() const {
    link::Status s;
    segment_->status.read(s);
    return s;
  }

  /// Runs until the state is `state` (true) or `max_cycles` pass (false).
  bool runUntil(link::MachineState state, int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      if (machine_.state() == state) return true;
      run();
    }
    return machine_.state() == state;
  }

  std::int64_t period_ns() const { return static_cast<std::int64_t>(1e9 / config_.control.rate); }

  bool silent = false;
  config::ArchiConfig config_;
  std::unique_ptr<link::Segment> segment_;
  drives::SimulatedArchiDrives drives_;
  machine::ArchiMachine machine_;
  std::int64_t now_ns_ = 1'000'000'000;
  std::uint64_t next_id_ = 1;
};

inline link::Command command(link::CommandType type) {
  link::Command c{};
  c.type = type;
  return c;
}

inline link::Command moveTo(double x, double y, double theta, double duration, int profile = 0) {
  link::Command c = command(link::CommandType::kMoveTo);
  c.pose[0] = x;
  c.pose[1] = y;
  c.pose[2] = theta;
  c.duration = duration;
  c.profile = profile;
  return c;
}

}  // namespace nacelle::testing
