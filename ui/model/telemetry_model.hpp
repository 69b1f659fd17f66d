// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's one view of the telemetry (PlotJuggler's lesson: data apart from widgets). It
// drains the link once per frame into the frame's batch, which the plots, the comparison, the
// program panel, the status bar and the mechanism view read; it counts what was shown and
// missed, marks the holes, knows when the robot last moved, and says when what was shown must
// be forgotten (another nacelle-rt, a clock that went back). Widgets keep no telemetry of
// their own, only what they draw.
//
// The recorder is the model's too, but reads on its own thread with its own ring reader: a GUI
// thread busy for a second would otherwise cost recorded samples. GUI thread.
//
// A reader holds a pointer into the link's segment: the model lets go of its readers (and stops
// the recording) when RtConnection says the connection is gone, which it says before it unmaps.

#include <QObject>
#include <QtGlobal>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "link/link_client.hpp"
#include "model/telemetry_recorder.hpp"

namespace nacelle::ui {

class RtConnection;

class TelemetryModel : public QObject {
  Q_OBJECT

 public:
  /// Follows `rt`: reads from each nacelle-rt it connects to, from the moment it connects.
  explicit TelemetryModel(RtConnection& rt, QObject* parent = nullptr);

  /// Reads every sample that came since the last call (the frame's batch). Emits cleared()
  /// first if the RT's clock went back, then frameReady() if anything came.
  void drain();

  /// This frame's new samples, oldest first; empty when nothing came.
  const std::vector<link::TelemetrySample>& batch() const { return batch_; }
  /// Whether samples were lost just before batch()[i]: a line must not be drawn across.
  bool gapBefore(std::size_t i) const { return gaps_[i] != 0; }
  /// The newest sample read (zeros before the first).
  const link::TelemetrySample& last() const { return last_; }
  /// Samples read from this nacelle-rt (over its reconnections; a new one starts at 0).
  std::uint64_t shown() const { return shown_; }
  /// Samples this nacelle-rt wrote that the model did not read in time (a new one: 0).
  std::uint64_t missed() const;
  /// A second after the last motion: the plots may go to their rest rate.
  bool resting() const;
  /// pid of the nacelle-rt whose samples the model holds; 0 before the first.
  qint64 rtPid() const { return rt_pid_; }
  /// The channels its samples hold (TelemetrySample::channels, by index); empty until read.
  const std::vector<link::ChannelInfo>& channels() const { return channels_; }
  /// Changes whenever channels() does: a binding by name resolves again.
  std::uint64_t channelsGeneration() const { return channels_generation_; }
  /// The index of channel `name` in channels(); -1 if none.
  int channelIndex(std::string_view name) const { return link::channelIndex(channels_, name); }
  /// Channel `name`'s value in `s`; NaN if there is none of that name (a lookup by name: for a
  /// figure a frame shows, not for every sample).
  double value(const link::TelemetrySample& s, std::string_view name) const {
    const int i = channelIndex(name);
    return i >= 0 ? s.channels[i] : std::numeric_limits<double>::quiet_NaN();
  }

  /// The full-rate recording to CSV (its own reader and thread, see above).
  TelemetryRecorder& recorder() { return recorder_; }
  const TelemetryRecorder& recorder() const { return recorder_; }

  /// Forgets what was shown (the plots and traces follow through cleared()).
  void clear();

 signals:
  /// What was shown belongs to another time line: forget it. `new_rt`: a restarted nacelle-rt
  /// (its counters start at 0 too), else a clock that went back.
  void cleared(bool new_rt);
  /// drain() read at least one sample: batch() holds them.
  void frameReady();
  /// The recording ended because its nacelle-rt went away (the model stops it then, while the
  /// segment its thread reads is still there): what it wrote.
  void recordingEnded(const RecordingSummary& summary);

 private:
  void onConnection(bool connected);
  void readChannels();

  RtConnection& rt_;
  std::optional<link::TelemetryReader> reader_;
  std::vector<link::TelemetrySample> batch_;
  std::vector<char> gaps_;  ///< by batch index (not vector<bool>: a plain array to read)
  link::TelemetrySample last_{};
  std::uint64_t shown_ = 0, previous_cycle_ = 0, missed_before_ = 0;
  double last_time_ = -1.0;        ///< RT time of the newest sample read
  double last_motion_time_ = 0.0;  ///< RT time of the newest sample moving or stopping
  qint64 rt_pid_ = 0;
  std::vector<link::ChannelInfo> channels_;
  std::uint64_t channels_generation_ = 0;
  TelemetryRecorder recorder_;
};

}  // namespace nacelle::ui
