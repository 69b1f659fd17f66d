// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot's telemetry is a record of its own (ArchiRecord, DextarRecord, …) and one function
// template, `channelsOf(sink, record)`, that names each field's channel with its unit and kind
// beside its value. Called once with a ChannelDeclaration it writes the segment's channel
// table; called every cycle with ChannelValues it writes the sample's values; a client's
// ChannelReader calls it to fill a record back from a sample, by name. The names and the values
// cannot fall out of step: they are the same lines. RT thread (ChannelValues): no allocation,
// no system call.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <vector>

#include "link/channel_list.hpp"
#include "link/link_layout.hpp"

namespace nacelle::telemetry {

class ChannelDeclaration {
 public:
  explicit ChannelDeclaration(link::ChannelTable& table) noexcept : table_(table) {}

  template <class Value>
  void operator()(const char* name, const char* unit, link::ChannelKind kind,
                  const Value&) noexcept {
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

  template <class Value>
  void operator()(const char*, const char*, link::ChannelKind, const Value& value) noexcept {
    if (count_ < link::kMaxChannels) values_[count_++] = static_cast<double>(value);
  }

 private:
  double (&values_)[link::kMaxChannels];
  std::uint32_t count_ = 0;
};

/// Reads a robot's record back out of telemetry samples by channel name: bound once to the
/// channel table the client read (LinkMonitor::channels()), then read() fills a Record from each
/// sample. A field whose channel the table lacks reads NaN (0 for a count); a value computed
/// from others in channelsOf (not a field) is skipped. Client side: bind() allocates.
template <class Record>
class ChannelReader {
 public:
  ChannelReader() = default;
  explicit ChannelReader(const std::vector<link::ChannelInfo>& channels) { bind(channels); }

  void bind(const std::vector<link::ChannelInfo>& channels) {
    Binder binder{channels, index_, 0};
    Record scratch{};
    channelsOf(binder, scratch);
    bound_ = binder.found;
  }
  /// Channels of the record the table has: 0 before bind() or for another robot's table.
  int bound() const noexcept { return bound_; }

  Record read(const link::TelemetrySample& s) const noexcept { return read(s.channels); }
  /// From any values in a table's order (Status::experiment's, a report's).
  Record read(const double (&values)[link::kMaxChannels]) const noexcept {
    Record r{};
    Filler filler{values, index_};
    channelsOf(filler, r);
    return r;
  }

 private:
  using Index = std::array<int, link::kMaxChannels>;

  struct Binder {
    const std::vector<link::ChannelInfo>& channels;
    Index& index;
    int found;
    std::uint32_t k = 0;
    template <class Value>
    void operator()(const char* name, const char*, link::ChannelKind, const Value&) {
      if (k >= link::kMaxChannels) return;
      const int i = link::channelIndex(channels, name);
      index[k++] = i;
      found += i >= 0 ? 1 : 0;
    }
  };

  struct Filler {
    const double (&values)[link::kMaxChannels];
    const Index& index;
    std::uint32_t k = 0;
    template <class Field>
    requires(!std::is_const_v<Field>) void operator()(const char*, const char*, link::ChannelKind,
                                                      Field& field) noexcept {
      const int i = k < link::kMaxChannels ? index[k] : -1;
      ++k;
      const double v = i >= 0 ? values[i] : std::numeric_limits<double>::quiet_NaN();
      if constexpr (std::is_floating_point_v<Field>) {
        field = v;
      } else {
        // A count on the wire as a double: anything beyond what the field holds reads 0.
        const double low =
            std::max(-1e15, static_cast<double>(std::numeric_limits<Field>::lowest()));
        const double high = std::min(1e15, static_cast<double>(std::numeric_limits<Field>::max()));
        field = v >= low && v <= high ? static_cast<Field>(v) : Field{};
      }
    }
    template <class Value>
    void operator()(const char*, const char*, link::ChannelKind, const Value&) noexcept {
      ++k;
    }
  };

  Index index_{};
  int bound_ = 0;
};

}  // namespace nacelle::telemetry
