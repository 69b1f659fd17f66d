// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The shared-memory segment between nacelle-rt and its clients (GUI, nacelle-ctl, tests).
//
// Plain fixed-size records and lock-free atomics only, so the segment means the same thing in
// every process that maps it. Any change to a record changes kAbiVersion; a client checks
// magic, ABI version and layout size before it touches anything else.

#include <atomic>
#include <cstdint>

#include "link/broadcast_ring.hpp"
#include "link/channel_table.hpp"
#include "link/spsc_ring.hpp"

namespace nacelle::link {

inline constexpr std::uint64_t kMagic = 0x314c4c4543414e;  // "NACELL1"
inline constexpr std::uint32_t kAbiVersion = 22;

inline constexpr std::uint32_t kClientSlots = 8;
inline constexpr std::uint32_t kCommandSlots = 32;      ///< per client
inline constexpr std::uint32_t kReplySlots = 32;        ///< per client
inline constexpr std::uint32_t kTelemetrySlots = 8192;  ///< 4 s at 2 kHz
inline constexpr std::uint32_t kEventSlots = 256;
inline constexpr std::uint32_t kTextSize = 240;
/// Harmonics of an identification excitation per coordinate (Command::series).
inline constexpr std::int32_t kMaxExcitationHarmonics = 8;

/// A robot is known to clients by its name alone (SegmentHeader::robot_name, as --robot takes
/// it) and by its channels; the link has no list of robots.
inline constexpr std::size_t kRobotNameSize = 16;

enum class MachineState : std::uint32_t {
  kDisabled = 0,  ///< drives off
  kEnabled = 1,   ///< holding position
  kMoving = 2,    ///< jog or trajectory
  kStopping = 3,  ///< controlled stop in progress (abort, watchdog, e-stop)
  kFault = 4,     ///< drives off, latched until reset
  /// Emergency stop: a controlled stop at the stop deceleration, then drives off; latched
  /// until an explicit reset, whoever pressed it and whatever the state was.
  kEstop = 5,
};

/// hardware.homing (Status::homing): absolute encoders need none; incremental ones are homed at a
/// reference pose or, where each actuator can move alone (DexTAR), on home switches.
enum class HomingMethod : std::uint32_t { kAbsolute = 0, kReferencePose = 1, kSwitches = 2 };

/// Where the latched e-stop came from (Status::estop_source).
enum class EstopSource : std::uint32_t {
  kNone = 0,
  kClientSlot,        ///< a client's kEstop command: estop_pid through estop_slot − 1
  kEstopWord,         ///< the header's slotless e-stop word, written by estop_pid
  kEstopChain,        ///< the hardware chain (the HAL component's estop-ok went FALSE)
  kSegmentTruncated,  ///< the segment's file lost its pages (truncated by another process)
};

enum class MotionKind : std::uint32_t { kNone = 0, kHold, kJog, kTrajectory, kStop };

enum class CommandType : std::uint32_t {
  kEnable = 1,
  kDisable,
  kEstop,
  kReset,
  kJog,        ///< continuous: axis, velocity; dead-man, refresh before jog_timeout
  kJogStep,    ///< incremental: axis, step, velocity
  kMoveTo,     ///< pose, duration, profile
  kRunPreset,  ///< name = the robot's preset ("archi-paper", "dextar-crossing")
  kAbort,      ///< controlled stop, then hold; flags 1: a program's Pause (its word)
  /// Settings of the robot's controller by name (its channels of kind kSetting: ARCHI's
  /// strategy and preload, DexTAR's eta1, eta2, epsilon, alpha): settings[0 .. setting_count),
  /// checked together and applied together or not at all; duration = the time to blend them in
  /// where the robot blends (ARCHI's strategy), else 0.
  kSetSettings,
  kSetGains,  ///< gains = natural frequency (Hz), damping ratio: every robot's loop
  /// An experiment the robot's machine hosts, by name (ARCHI's "strategy-comparison": one move
  /// once per strategy, back to its start between runs): its move is the preset named by
  /// `preset`, or (preset empty) pose, duration, profile from the pose held when it arrives.
  /// Its progress and results are Status::experiment.
  kRunExperiment,
  /// Enable a robot that rests beyond a soft limit: only slow jogs that lead back inside are
  /// allowed until it is inside again (LinuxCNC's "override limits").
  kEnableRecovery,
  /// flags 1: enter commissioning mode (the force limit and jog speeds scaled down, no moves),
  /// flags 0: leave it.
  kCommissioning,
  /// Home by reference pose, with the drives off: the robot rests at `pose` (a fixture), and
  /// the drive offsets follow from the inverse kinematics.
  kHome,
  /// One coordinate of the next identification excitation (trajectory/excitation.hpp): axis =
  /// the coordinate (x, y, θ; DexTAR x, y), count = its harmonics H, series[0][h] = a_h+1 and
  /// series[1][h] = b_h+1 (velocity, m/s or rad/s). Held for this client until kExcite.
  kExcitationSeries,
  /// Runs the excitation whose every coordinate this client sent: pose = its start (where the
  /// robot must be held), duration = the period (s), count = the periods, profile = H. Checked
  /// before it starts, like a move; TelemetrySample::excitation_period counts its periods.
  kExcite,
};

/// Command::flags.
inline constexpr std::int32_t kJogContinue = 1;  ///< a refresh of a running jog, never a start

/// Jog axes: Cartesian x, y, θ, then drives 1–4 (ARCHI) or motors 1–2 (DexTAR).
inline constexpr std::int32_t kJogAxisCount = 7;

/// Settings one kSetSettings carries at most (DexTAR's overconstraint and blend are two each).
inline constexpr std::uint32_t kMaxCommandSettings = 4;

/// A setting's new value, by its channel's name.
struct SettingValue {
  char name[kChannelNameSize] = {};
  double value = 0.0;
};

/// What a client asks. Nothing here is any robot's own: a robot's settings, presets and
/// experiments are named (its channel table names its settings), and its machine says no to a
/// name it does not have.
struct Command {
  std::uint64_t id = 0;  ///< unique per client, echoed in the reply
  CommandType type{};
  std::int32_t axis = 0;
  std::int32_t profile = 0;  ///< trajectory::ProfileKind
  std::int32_t count = 0;    ///< kExcitationSeries: harmonics; kExcite: periods
  std::int32_t flags = 0;    ///< kJogContinue
  std::uint32_t setting_count = 0;
  char name[kChannelNameSize] = {};    ///< kRunPreset: the preset; kRunExperiment: the experiment
  char preset[kChannelNameSize] = {};  ///< kRunExperiment: its move's preset, "" for pose
  SettingValue settings[kMaxCommandSettings] = {};  ///< kSetSettings
  double pose[3] = {};
  double velocity = 0.0;  ///< jog: m/s or rad/s
  double step = 0.0;      ///< jog step: m or rad
  double duration = 0.0;  ///< s
  double gains[2] = {};
  double series[2][kMaxExcitationHarmonics] = {};  ///< kExcitationSeries: a, b
};

enum class ReplyStatus : std::uint32_t { kAccepted = 1, kRejected = 2 };

enum class RejectReason : std::uint32_t {
  kNone = 0,
  kUnknownCommand,
  kNotFinite,    ///< a field is NaN or infinite
  kOutOfRange,   ///< a field is outside what the command allows
  kBadState,     ///< the command makes no sense in the current state
  kUnreachable,  ///< target outside the workspace or too near a singularity
  kLimit,        ///< the motion would exceed a drive speed or force limit
  kNotOwner,     ///< another client owns the current motion
  kUnsupported,  ///< not for this robot
  /// A jog's refresh (kJogContinue) after the jog ended: released, its dead-man expired, a
  /// stop or a limit; the text says which. A client shows it and waits for a new press.
  kJogEnded,
};

struct Reply {
  std::uint64_t command_id = 0;
  std::uint64_t cycle = 0;  ///< the RT cycle that acted on the command
  ReplyStatus status{};
  RejectReason reason{};
  char text[kTextSize] = {};
};

/// One control cycle, published every cycle: what every robot has, then the values of the
/// segment's channel table (Segment::channels), which the robot's machine declares. A robot's
/// own quantities are channels, never fields here (telemetry::ChannelReader reads them by name).
struct TelemetrySample {
  std::uint64_t cycle = 0;  ///< the RT loop's cycle count, = sequence number
  double time = 0.0;        ///< s since nacelle-rt started
  std::uint32_t state = 0, motion = 0;
  double wake_latency_us = 0.0, compute_us = 0.0;
  std::uint32_t rt_flags = 0;  ///< kRtFifo | kRtPinned | kRtMemoryLocked
  /// k + 1 while period k of an identification excitation (kExcite) runs, else 0: a recording
  /// takes the cycles where it is not 0.
  std::uint32_t excitation_period = 0;
  double channels[kMaxChannels] = {};
};

enum class ExperimentState : std::uint32_t { kNone = 0, kRunning, kDone, kFailed };

/// The latest experiment a robot's machine ran for a client (ARCHI's strategy comparison,
/// kRunExperiment "strategy-comparison"): its progress, and what it measured as the values of the
/// segment's report table (Segment::report_channels), which the machine declares as it does its
/// telemetry's.
struct ExperimentReport {
  std::uint64_t id = 0;  ///< the command that started it
  ExperimentState state = ExperimentState::kNone;
  std::uint32_t steps_done = 0;  ///< its runs measured so far
  std::uint32_t steps = 0;       ///< its runs in all
  std::uint32_t reserved = 0;
  char text[kTextSize] = {};  ///< why it failed
  double values[kMaxChannels] = {};
};

enum class EventLevel : std::uint32_t { kInfo = 0, kWarning = 1, kError = 2 };

struct Event {
  std::uint64_t cycle = 0;
  double time = 0.0;
  EventLevel level{};
  std::uint32_t code = 0;  ///< RejectReason, or 0
  char text[kTextSize] = {};
};

/// What nacelle-rt's real-time setup obtained (Status::rt_flags, TelemetrySample::rt_flags).
inline constexpr std::uint32_t kRtFifo = 1;          ///< SCHED_FIFO
inline constexpr std::uint32_t kRtPinned = 2;        ///< pinned to one CPU
inline constexpr std::uint32_t kRtMemoryLocked = 4;  ///< mlockall
inline constexpr std::uint32_t kRtAll = kRtFifo | kRtPinned | kRtMemoryLocked;

/// Percentiles of a timing histogram (µs).
struct TimingFigures {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};

/// How a motion ended, as SlotMotion::result and Status::last_motion_result carry it (a
/// number on the wire; its text is link::motionResultName). An enum in a struct, not an enum
/// class: the fields stay plain 32-bit numbers, the layout is unchanged.
struct MotionResult {
  enum : std::uint32_t { kRunning = 0, kDone = 1, kStopped = 2, kFaulted = 3 };
};

/// One client's latest motion: a client waits for its own motion here, where no other
/// client's motion can overwrite it (Status::last_motion_id is the machine's latest, whoever
/// started it).
struct SlotMotion {
  std::uint64_t id = 0;  ///< command id of the latest motion this slot started
  std::uint32_t result = MotionResult::kRunning;  ///< a MotionResult
  std::uint32_t reserved = 0;
};

struct Status {
  std::uint64_t cycle = 0;
  double time = 0.0;
  std::int64_t rt_heartbeat_ns = 0;  ///< CLOCK_MONOTONIC of the last cycle
  MachineState state = MachineState::kDisabled;
  MotionKind motion = MotionKind::kNone;
  std::int32_t motion_owner = -1;  ///< client slot that owns the motion, -1 none
  double pose[3] = {};             ///< estimate
  /// The gains of MachineBase's setGains (kSetGains). A robot's other settings (ARCHI's
  /// strategy and preload, DexTAR's ε, α, η) are its telemetry channels of kind kSetting.
  double natural_frequency = 0.0, damping_ratio = 0.0;
  /// The limit of the configuration nacelle-rt runs: ARCHI's drive force (N), DexTAR's motor
  /// torque (N·m). What a client's margins are to, whatever config the client has at hand.
  double drive_limit = 0.0;
  TimingFigures wake_latency, compute;
  std::uint64_t overruns = 0;
  std::uint64_t motions_completed = 0;  ///< moves that reached their end
  std::uint64_t last_motion_id = 0;     ///< command id of the latest accepted motion
  std::uint32_t last_motion_result = MotionResult::kRunning;  ///< a MotionResult
  char fault[kTextSize] = {};
  std::uint32_t fault_drives = 0;  ///< bit i: the latched fault concerns drive (motor) i + 1
  std::int32_t estop_pid = 0;      ///< process that pressed the latched e-stop (0: none)
  std::uint32_t estop_slot = 0;    ///< client slot + 1 it came through, 0 the header word
  EstopSource estop_source = EstopSource::kNone;
  std::uint32_t reserved_estop = 0;
  std::int64_t estop_ns = 0;  ///< CLOCK_MONOTONIC of the cycle that engaged it
  /// The header's e-stop request count nacelle-rt has acted on: a client whose request
  /// (requestEstop's return) is at most this knows its press was taken, whoever else pressed.
  std::uint64_t estop_requests_seen = 0;
  std::uint32_t recovery = 0;  ///< 1 while enabled beyond a soft limit (slow jogs back in)
  /// In commissioning mode: the share (0, 1] of the force (torque) limit and jog speeds in
  /// force; 0 out of it.
  /// 0 while a robot with incremental encoders has not been homed (reference-pose homing):
  /// slow drive jogs only, no moves.
  std::uint32_t homed = 1;
  /// How this robot is homed (hardware.homing): what the console offers for it.
  HomingMethod homing = HomingMethod::kAbsolute;
  double commissioning = 0.0;
  std::uint32_t rt_flags = 0;    ///< kRtFifo | kRtPinned | kRtMemoryLocked: what the setup got
  std::int32_t rt_priority = 0;  ///< SCHED_FIFO priority obtained, 0 none
  std::int32_t rt_cpu = -1;      ///< CPU the RT thread is pinned to, -1 none
  /// ms the RT's own clock (one period per cycle) lags the wall clock since its first cycle:
  /// grows by a period per overrun (see the README's clock policy).
  double lag_ms = 0.0;
  ExperimentReport experiment;            ///< the latest experiment (kRunExperiment)
  SlotMotion slot_motions[kClientSlots];  ///< by client slot
};

/// A client's place in the segment: its own command and reply rings and its heartbeat.
struct ClientSlot {
  std::atomic<std::int32_t> pid{0};           ///< 0: free
  std::atomic<std::uint32_t> generation{0};   ///< bumped at every claim
  std::atomic<std::int64_t> heartbeat_ns{0};  ///< CLOCK_MONOTONIC, written by the client
  SpscRing<Command, kCommandSlots> commands;
  SpscRing<Reply, kReplySlots> replies;
};

struct SegmentHeader {
  std::atomic<std::uint64_t> magic{0};  ///< written last: a half-made segment has none
  std::uint32_t abi_version = 0;
  std::uint32_t layout_size = 0;
  std::uint32_t reserved1 = 0;
  char robot_name[kRobotNameSize] = {};  ///< as --robot takes it ("archi")
  /// nacelle-hal's pid when the machine runs in LinuxCNC's HAL (0: a standalone nacelle-rt):
  /// the machine stops when its host dies, and the next nacelle-hal knows the HAL is left over.
  std::int32_t host_pid = 0;
  std::int64_t period_ns = 0;
  std::int32_t rt_pid = 0;
  std::uint32_t telemetry_slots = 0;
  /// The e-stop that needs no client slot: any process that can open the segment writes its
  /// pid to estop_pid, then increments estop_requests; nacelle-rt reads the count every cycle
  /// and any change is an e-stop (garbage included: in doubt, stop).
  std::atomic<std::int32_t> estop_pid{0};
  std::uint32_t reserved2 = 0;
  std::atomic<std::uint64_t> estop_requests{0};
  /// Disable without a slot, the same way: a client locked out of every slot (eight frozen
  /// processes holding them) can still turn the drives off, after a controlled stop if moving.
  std::atomic<std::int32_t> disable_pid{0};
  std::uint32_t reserved3 = 0;
  std::atomic<std::uint64_t> disable_requests{0};
};

/// A fixed-size text read from the segment ends within its array, whatever a writer (a
/// scribbling client included) left there, and holds only printable UTF-8: a control byte (an
/// ANSI escape reaching a terminal) or a byte that starts no valid sequence reads as '?'.
/// Every reader applies these to what it copied out before any text in it is used.
template <std::size_t N>
inline void terminateText(char (&text)[N]) {
  text[N - 1] = '\0';
  for (std::size_t i = 0; i < N && text[i] != '\0';) {
    const auto byte = static_cast<unsigned char>(text[i]);
    std::size_t length = byte < 0x80                    ? 1
                         : byte >= 0xc2 && byte <= 0xdf ? 2
                         : byte >= 0xe0 && byte <= 0xef ? 3
                         : byte >= 0xf0 && byte <= 0xf4 ? 4
                                                        : 0;
    for (std::size_t k = 1; k < length; ++k)
      if (i + k >= N || (static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) length = 0;
    // C1 controls (U+0080–U+009F) too: some terminals take U+009B for an escape.
    const bool c1 = length == 2 && byte == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0;
    if (length == 0 || c1 || (length == 1 && (byte < 0x20 || byte == 0x7f))) {
      text[i++] = '?';
      continue;
    }
    i += length;
  }
}
inline void sanitize(Event& e) {
  terminateText(e.text);
}
inline void sanitize(Reply& r) {
  terminateText(r.text);
}
inline void sanitize(Status& s) {
  terminateText(s.fault);
  terminateText(s.experiment.text);
}
inline void sanitize(TelemetrySample&) {}

struct Segment {
  SegmentHeader header;
  ChannelTable channels;         ///< what TelemetrySample::channels hold, declared by the machine
  ChannelTable report_channels;  ///< what Status::experiment's values hold, the same way
  SeqlockCell<Status> status;
  ClientSlot clients[kClientSlots];
  BroadcastRing<TelemetrySample, kTelemetrySlots> telemetry;
  BroadcastRing<Event, kEventSlots> events;
};

}  // namespace nacelle::link
