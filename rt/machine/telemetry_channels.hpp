// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot's telemetry channels are one function template, `channels(sink, ...)`, that names
// each channel with its unit and kind beside its value. Called once with a ChannelDeclaration
// it writes the segment's channel table; called every cycle with ChannelValues it writes the
// sample's values. The names and the values cannot fall out of step: they are the same lines.
// RT thread (ChannelValues): no allocation, no system call.

#include <cstdio>

#include "link/link_layout.hpp"

namespace nacelle::machine {

class ChannelDeclaration {
 public:
  explicit ChannelDeclaration(link::ChannelTable& table) noexcept : table_(table) {}

  void operator()(const char* name, const char* unit, link::ChannelKind kind, double) noexcept {
    if (declared_++ >= link::kMaxChannels) return;  // a test holds every robot under the limit
    link::Channel& c = table_.channels[declared_ - 1];
    std::snprintf(c.name, sizeof c.name, "%s", name);
    std::snprintf(c.unit, sizeof c.unit, "%s", unit);
    c.kind = kind;
  }
  /// Publishes the table (its count, last): clients bind by name from then on.
  void publish() noexcept {
    table_.count.store(declared_ < link::kMaxChannels ? declared_ : link::kMaxChannels,
                       std::memory_order_release);
  }
  /// Channels the robot named, kept or not (more than kMaxChannels: a robot's bug).
  std::uint32_t declared() const noexcept { return declared_; }

 private:
  link::ChannelTable& table_;
  std::uint32_t declared_ = 0;
};

class ChannelValues {
 public:
  explicit ChannelValues(double (&values)[link::kMaxChannels]) noexcept : values_(values) {}

  void operator()(const char*, const char*, link::ChannelKind, double value) noexcept {
    if (count_ < link::kMaxChannels) values_[count_++] = value;
  }

 private:
  double (&values_)[link::kMaxChannels];
  std::uint32_t count_ = 0;
};

}  // namespace nacelle::machine
