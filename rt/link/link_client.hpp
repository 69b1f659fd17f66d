// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the GUI, nacelle-ctl and the tests use to talk to a running nacelle-rt.
//
// LinkMonitor attaches without a client slot: status, telemetry, events and the e-stop word.
// Readers (plots, watch, status, recorders) use it read-only, so any number of them can run and
// none can take a slot a commanding client needs, nor disturb nacelle-rt. LinkClient adds a
// claimed slot (own command and reply rings, own heartbeat) for commands.
// Not RT code; one object per thread.

#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "link/channel_list.hpp"
#include "link/link_names.hpp"
#include "link/segment.hpp"

namespace nacelle::link {

using TelemetryReader =
    RingReader<BroadcastRing<TelemetrySample, kTelemetrySlots>, TelemetrySample>;
using EventReader = RingReader<BroadcastRing<Event, kEventSlots>, Event>;

/// CLOCK_MONOTONIC in ns, the clock of every heartbeat in the segment.
std::int64_t monotonicNs();

/// A running nacelle-rt, seen from outside: alive, and how long since its last cycle.
struct RtLiveness {
  bool process = false;      ///< its process exists (not a zombie)
  bool fresh = false;        ///< its last cycle is within the staleness bound
  double last_cycle_ms = 0;  ///< ms since its last cycle (CLOCK_MONOTONIC)
};

class LinkMonitor {
 public:
  /// Attaches to /nacelle-NAME without a slot. kEmergency only to press the e-stop or disable
  /// (it attaches whatever the header says; doubts() tells what looked wrong).
  explicit LinkMonitor(const std::string& name, Access access = Access::kReadOnly,
                       std::uint32_t expected_abi = kAbiVersion);

  /// The status block; throws LinkError if it cannot be read consistently.
  Status status() const;

  /// nacelle-rt's process exists and its loop has run within `stale` (default 1 s: a late
  /// cycle on a loaded machine is not a lost RT).
  bool rtAlive(std::chrono::milliseconds stale = std::chrono::milliseconds(1000)) const;
  RtLiveness liveness(std::chrono::milliseconds stale = std::chrono::milliseconds(1000)) const;

  /// The e-stop that needs no slot: nacelle-rt acts on it in the next cycle it runs. Returns
  /// the request count written; throws LinkError on a read-only monitor.
  std::uint64_t requestEstop();
  /// Disable without a slot (the header's disable word): drives off, after a controlled stop
  /// if moving. Returns the request count written; throws LinkError on a read-only monitor.
  std::uint64_t requestDisable();

  TelemetryReader telemetry(bool from_now = true) const {
    return TelemetryReader(client_.segment().telemetry, from_now);
  }
  EventReader events(bool from_now = true) const {
    return EventReader(client_.segment().events, from_now);
  }
  const SegmentHeader& header() const { return client_.segment().header; }
  /// The robot's name as --robot takes it ("archi"), printable whatever the header holds.
  std::string robotName() const {
    char name[kRobotNameSize];
    std::memcpy(name, header().robot_name, sizeof name);
    terminateText(name);
    return name;
  }
  /// The channels the machine declared (empty until it has): what TelemetrySample::channels
  /// hold, by index.
  std::vector<ChannelInfo> channels() const { return readChannels(client_.segment().channels); }
  /// The names of Status::experiment's values, declared the same way (empty for a robot
  /// without an experiment).
  std::vector<ChannelInfo> reportChannels() const {
    return readChannels(client_.segment().report_channels);
  }
  /// The newest telemetry sample; false before the first (or while the ring is scribbled). A
  /// robot's settings (kind kSetting: ARCHI's strategy, DexTAR's ε) are read here.
  bool latestSample(TelemetrySample& out) const;
  /// Channel `name` of the newest sample; NaN if there is none, or no channel of that name.
  double latestValue(std::string_view name) const;

  /// What an emergency attach found wrong with the segment (empty: nothing).
  const std::string& doubts() const { return client_.doubts(); }
  /// The pid of the nacelle-rt whose segment we attached to.
  std::int32_t rtPid() const { return client_.rtPid(); }

  /// Status reads that held what nacelle-rt cannot have written (and were read again).
  std::uint64_t statusCorruptions() const { return corruptions_; }

 protected:
  RtLiveness livenessOnce(std::chrono::milliseconds stale) const;

  SegmentClient client_;
  std::string name_;
  mutable std::uint64_t corruptions_ = 0;
};

class LinkClient : public LinkMonitor {
 public:
  /// Attaches to /nacelle-NAME and claims a free client slot (or one whose process is gone, or
  /// failing those one whose process has been silent for 5 s and owns no motion).
  explicit LinkClient(const std::string& name, std::uint32_t expected_abi = kAbiVersion);
  ~LinkClient();
  LinkClient(const LinkClient&) = delete;
  LinkClient& operator=(const LinkClient&) = delete;

  /// Sends a command (its id is filled in) and returns the id; throws LinkError if the ring
  /// is full (nacelle-rt not draining it).
  std::uint64_t send(Command command);

  /// The reply to command `id`, waiting up to `timeout`; heartbeats while it waits.
  std::optional<Reply> waitReply(std::uint64_t id, std::chrono::milliseconds timeout);

  /// The next reply in this client's ring, whichever command it answers, without waiting
  /// (a console that must keep painting matches them to its requests itself); nullopt when
  /// none is there. Throws LinkError once the slot is no longer ours.
  std::optional<Reply> takeReply();

  /// Sends and waits; throws LinkError if no reply comes in time.
  Reply request(const Command& command,
                std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

  /// Tells nacelle-rt this client is alive; call at least every 50 ms while it owns a motion.
  /// False (and nothing written) once the slot is no longer ours.
  bool heartbeat();

  /// The slot is still ours: another client takes it only after this process was silent for
  /// seconds while it held no motion (a stopped or hung process). send() and waitReply()
  /// throw LinkError once it is not.
  bool ownsSlot() const;

  /// This client's motion `id` as `s` shows it: its result (a MotionResult), or nullopt if our
  /// slot's latest motion is another one.
  std::optional<std::uint32_t> motionResult(const Status& s, std::uint64_t id) const;

  int slot() const { return slot_; }
  /// pid of the silent process whose slot this client took, 0 if the slot was free.
  std::int32_t reclaimedFrom() const { return reclaimed_from_; }

 private:
  void requireSlot() const;

  int slot_ = -1;
  std::uint32_t generation_ = 0;
  std::int32_t reclaimed_from_ = 0;
  std::uint64_t next_id_ = 1;
};

}  // namespace nacelle::link
