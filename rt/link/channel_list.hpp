// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The segment's channel table as a client reads it (see channel_table.hpp), and the lookup by
// name that plots, tables and recordings bind through.

#include <string>
#include <string_view>
#include <vector>

#include "link/channel_table.hpp"

namespace nacelle::link {

struct ChannelInfo {
  std::string name;
  std::string unit;  ///< empty: a pure number
  ChannelKind kind = ChannelKind::kMeasured;
};

/// Every declared channel, in the order of TelemetrySample::channels: at most kMaxChannels,
/// each name and unit ended within its array and printable whatever a scribbler left there.
/// Empty while the machine has declared none.
std::vector<ChannelInfo> readChannels(const ChannelTable& table);

/// The link's jog axis (0 x, 1 y, 2 θ, 3 on the drives) a channel of kind kJogSpeed declares
/// by its name; -1 for any other channel (another kind, or a name of no jog axis).
int jogAxisOf(const ChannelInfo& channel);
/// The name of the kJogSpeed channel of jog axis `axis` ("jog_x", "jog_drive2"); empty if none.
std::string jogSpeedChannel(int axis);

/// The index of channel `name` in `channels`; -1 if it has none of that name.
int channelIndex(const std::vector<ChannelInfo>& channels, std::string_view name);

}  // namespace nacelle::link
