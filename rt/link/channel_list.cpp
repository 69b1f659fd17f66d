// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/channel_list.hpp"

#include <algorithm>

#include "link/link_layout.hpp"

namespace nacelle::link {

std::vector<ChannelInfo> readChannels(const ChannelTable& table) {
  const std::uint32_t count = std::min(table.count.load(std::memory_order_acquire), kMaxChannels);
  std::vector<ChannelInfo> out;
  out.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    Channel c = table.channels[i];  // a copy: terminated and cleaned here, not in the segment
    terminateText(c.name);
    terminateText(c.unit);
    // A kind no machine declares (a scribbled word) reads as a diagnostic: a plain number.
    if (static_cast<std::uint32_t>(c.kind) > static_cast<std::uint32_t>(ChannelKind::kJogSpeed))
      c.kind = ChannelKind::kDiagnostic;
    out.push_back({c.name, c.unit, c.kind});
  }
  return out;
}

int jogAxisOf(const ChannelInfo& channel) {
  if (channel.kind != ChannelKind::kJogSpeed) return -1;
  for (int axis = 0; axis < static_cast<int>(kJogAxisCount); ++axis)
    if (channel.name == jogSpeedChannel(axis)) return axis;
  return -1;
}

std::string jogSpeedChannel(int axis) {
  if (axis < 0 || axis >= static_cast<int>(kJogAxisCount)) return {};
  if (axis < 3) return std::string("jog_") + (axis == 0 ? "x" : axis == 1 ? "y" : "theta");
  return "jog_drive" + std::to_string(axis - 2);
}

int channelIndex(const std::vector<ChannelInfo>& channels, std::string_view name) {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace nacelle::link
