// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/telemetry_model.hpp"

#include "connection/rt_connection.hpp"

#include <algorithm>

namespace nacelle::ui {

TelemetryModel::TelemetryModel(RtConnection& rt, QObject* parent) : QObject(parent), rt_(rt) {
  connect(&rt_, &RtConnection::connectionChanged, this, &TelemetryModel::onConnection);
  onConnection(rt_.connected());
}

std::uint64_t TelemetryModel::missed() const {
  return missed_before_ + (reader_ ? reader_->missed() : 0);
}

bool TelemetryModel::resting() const {
  return last_.time - last_motion_time_ > 1.0;
}

void TelemetryModel::onConnection(bool connected) {
  if (reader_) missed_before_ += reader_->missed();
  reader_.reset();
  if (!connected) {
    // The segment is going away: keep what the recording has.
    if (recorder_.recording()) emit recordingEnded(recorder_.stop());
    return;
  }
  if (rt_.client() == nullptr) return;
  // Another nacelle-rt (a restart): its clock starts at 0, old samples mean nothing. The same
  // one again keeps its count: the samples of the outage are a hole the next one marks.
  const bool new_rt = rt_pid_ != 0 && rt_.rtPid() != rt_pid_;
  rt_pid_ = rt_.rtPid();
  reader_.emplace(rt_.client()->telemetry(true));
  readChannels();
  if (new_rt) {
    clear();
    // The status bar's totals are this nacelle-rt's: they carried over a Restart.
    shown_ = 0;
    missed_before_ = 0;
    emit cleared(true);
  }
}

void TelemetryModel::readChannels() {
  // Another nacelle-rt may be another robot, or the same one with other channels.
  std::vector<link::ChannelInfo> channels = rt_.client()->channels();
  const bool changed = channels.size() != channels_.size() ||
                       !std::equal(channels.begin(), channels.end(), channels_.begin(),
                                   [](const link::ChannelInfo& a, const link::ChannelInfo& b) {
                                     return a.name == b.name && a.unit == b.unit;
                                   });
  if (!changed) return;
  channels_ = std::move(channels);
  ++channels_generation_;
}

void TelemetryModel::clear() {
  batch_.clear();
  gaps_.clear();
  previous_cycle_ = 0;
  last_time_ = -1.0;
  last_motion_time_ = 0.0;
}

void TelemetryModel::drain() {
  batch_.clear();
  gaps_.clear();
  if (!reader_) return;
  // A machine declares its channels just after its segment is made: one attached in between
  // reads none at first.
  if (channels_.empty() && rt_.client() != nullptr) readChannels();
  link::TelemetrySample s;
  while (reader_->next(s)) {
    if (last_time_ >= 0.0 && s.time < last_time_) {
      // A clock that went back: what came before this sample is of another time line.
      clear();
      emit cleared(false);
    }
    last_time_ = s.time;
    // Missed samples: a hole that no line may be drawn across.
    gaps_.push_back(shown_ > 0 && previous_cycle_ != 0 && s.cycle != previous_cycle_ + 1);
    previous_cycle_ = s.cycle;
    ++shown_;
    if (s.state == static_cast<std::uint32_t>(link::MachineState::kMoving) ||
        s.state == static_cast<std::uint32_t>(link::MachineState::kStopping))
      last_motion_time_ = s.time;
    batch_.push_back(s);
  }
  if (batch_.empty()) return;
  last_ = batch_.back();
  emit frameReady();
}

}  // namespace nacelle::ui
