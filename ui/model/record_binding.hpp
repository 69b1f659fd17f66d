// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot's record (telemetry::ArchiRecord, telemetry::DextarRecord) read out of the model's
// samples by channel name, bound again whenever the model's channel table changes (another
// nacelle-rt, a robot that declared late). What a robot's own view or panel reads through.

#include <cstdint>
#include <limits>

#include "link/link_layout.hpp"
#include "model/telemetry_model.hpp"
#include "telemetry/telemetry_channels.hpp"

namespace nacelle::ui {

template <class Record>
class RecordBinding {
 public:
  explicit RecordBinding(const TelemetryModel& model) : model_(model) {}

  Record read(const link::TelemetrySample& s) {
    if (generation_ != model_.channelsGeneration()) {
      reader_.bind(model_.channels());
      generation_ = model_.channelsGeneration();
    }
    return reader_.read(s);
  }

 private:
  const TelemetryModel& model_;
  telemetry::ChannelReader<Record> reader_;
  std::uint64_t generation_ = std::numeric_limits<std::uint64_t>::max();
};

}  // namespace nacelle::ui
