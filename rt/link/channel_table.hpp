// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The telemetry's self-description: the robot's machine declares its channels (name, unit,
// kind) in the segment once, and each TelemetrySample carries their values in that order. A
// client binds what it shows (plots, tables, recordings) by channel name, so that a robot's new
// channel is a line in its machine and changes neither the layout nor any client.

#include <atomic>
#include <cstdint>

namespace nacelle::link {

inline constexpr std::uint32_t kMaxChannels = 96;
inline constexpr std::size_t kChannelNameSize = 24;
inline constexpr std::size_t kChannelUnitSize = 8;

/// Where a channel's value comes from, for a client that groups or colours them.
enum class ChannelKind : std::uint32_t {
  kMeasured = 0,    ///< read from the drives (positions, velocities)
  kDesired = 1,     ///< the setpoint
  kEstimated = 2,   ///< the controller's estimate (pose, velocity, its error)
  kCommanded = 3,   ///< sent to the drives, or asked by the control law
  kTruth = 4,       ///< the simulated plant's own (a simulated robot only)
  kDiagnostic = 5,  ///< a figure of the controller (a singularity measure, a residual)
  kSetting = 6,     ///< a setting of the controller, constant until a command changes it
  /// A jog axis the robot takes, its value the axis's top jog speed now (commissioning lowers
  /// it), named jog_ and the link's jog axis: jog_x, jog_y, jog_theta, jog_drive1 … jog_drive4
  /// (jogAxisOf, channel_list.hpp). A console builds its jog panel from these.
  kJogSpeed = 7,
};

struct Channel {
  char name[kChannelNameSize] = {};  ///< unique in its table ("F1", "error_x")
  char unit[kChannelUnitSize] = {};  ///< SI ("N", "m", "rad/s"); empty: a pure number
  ChannelKind kind = ChannelKind::kMeasured;
  std::uint32_t reserved = 0;
};

struct ChannelTable {
  /// Written last, with release: a client that reads 0 reads again later (the machine
  /// declares its channels once, after the segment is made).
  std::atomic<std::uint32_t> count{0};
  std::uint32_t reserved = 0;
  Channel channels[kMaxChannels];
};

}  // namespace nacelle::link
