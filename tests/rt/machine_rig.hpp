// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-rt's machine (ARCHI's or DexTAR's) on virtual time over a Segment in ordinary
// memory, with one client slot claimed by the test: the state machine exercised cycle by
// cycle, deterministically.

#include <memory>
#include <optional>

#include <unistd.h>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "drives/simulated_archi_drives.hpp"
#include "drives/simulated_dextar_motors.hpp"
#include "link/channel_list.hpp"
#include "machine/archi_machine.hpp"
#include "machine/dextar_machine.hpp"
#include "support/commands.hpp"
#include "telemetry/telemetry_channels.hpp"

namespace nacelle::testing {

template <class Config, class Drives, class Machine, class Settings, class Home,
          class Record = typename Machine::Record>
class BasicMachineRig {
 public:
  static constexpr int kClient = 0;

  BasicMachineRig(const Config& config, const Home& home, const Settings& settings = {})
      : config_(config),
        segment_(std::make_unique<link::Segment>()),
        drives_(config_.model, config_.plant, 1.0 / config_.control.rate, home),
        machine_(config_, settings, *segment_, drives_) {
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

  /// Presses the e-stop through the header word, as a process without a slot does.
  void pressEstopWord(std::int32_t pid = 4242) {
    segment_->header.estop_pid = pid;
    segment_->header.estop_requests.fetch_add(1);
  }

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

  /// The robot's record in sample `s`, read back by channel name as a client reads it.
  Record record(const link::TelemetrySample& s) const {
    if (!reader_) reader_.emplace(link::readChannels(segment_->channels));
    return reader_->read(s);
  }
  /// The newest sample the machine published, and its record.
  link::TelemetrySample lastSample() const {
    link::TelemetrySample s{};
    segment_->telemetry.read(segment_->telemetry.published() - 1, s);
    return s;
  }
  Record lastRecord() const { return record(lastSample()); }
  /// What the status's experiment report holds, read back by the names the machine declared.
  template <class Report>
  Report experimentReport() const {
    return telemetry::ChannelReader<Report>(link::readChannels(segment_->report_channels))
        .read(status().experiment.values);
  }

  std::int64_t period_ns() const { return static_cast<std::int64_t>(1e9 / config_.control.rate); }

  bool silent = false;
  Config config_;
  std::unique_ptr<link::Segment> segment_;
  Drives drives_;
  Machine machine_;
  std::int64_t now_ns_ = 1'000'000'000;
  std::uint64_t next_id_ = 1;

 private:
  mutable std::optional<telemetry::ChannelReader<Record>> reader_;
};

class MachineRig
    : public BasicMachineRig<config::ArchiConfig, drives::SimulatedArchiDrives,
                             machine::ArchiMachine, machine::MachineSettings, archi::Pose> {
 public:
  explicit MachineRig(const archi::Pose& home = archi::Pose(0.95, -0.5, std::numbers::pi / 2),
                      const machine::MachineSettings& settings = {})
      : BasicMachineRig(config::loadArchiConfig(config::defaultRobotConfig("archi")), home,
                        settings) {}
};

class DextarRig : public BasicMachineRig<config::DextarConfig, drives::SimulatedDextarMotors,
                                         machine::DextarMachine, machine::DextarMachineSettings,
                                         five_bar::Point> {
 public:
  explicit DextarRig(const five_bar::Point& home = five_bar::Point(0.0, 0.15))
      : BasicMachineRig(config::loadDextarConfig(config::defaultRobotConfig("dextar")), home) {}
};

}  // namespace nacelle::testing
