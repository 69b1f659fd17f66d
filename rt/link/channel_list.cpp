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
    if (static_cast<std::uint32_t>(c.kind) > static_cast<std::uint32_t>(ChannelKind::kSetting))
      c.kind = ChannelKind::kDiagnostic;
    out.push_back({c.name, c.unit, c.kind});
  }
  return out;
}

int channelIndex(const std::vector<ChannelInfo>& channels, std::string_view name) {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace nacelle::link
