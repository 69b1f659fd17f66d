// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's status bar: a recording under way, the RT's state, its loop's health (rate,
// wake-up latency, overruns of the last 10 s, lag, real-time or not), the samples shown and
// missed, and the console's own frame rate and GUI-thread load. Its texts change once a second
// (and at once when the RT comes or goes or the machine's state changes). GUI thread.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <array>
#include <cstdint>

#include "link/link_layout.hpp"

class QLabel;
class QStatusBar;

namespace nacelle::ui {

class RtConnection;
class TelemetryModel;

class ConsoleStatusBar : public QObject {
 public:
  ConsoleStatusBar(QStatusBar* bar, QObject* parent);

  /// A frame was drawn (for the frame rate).
  void countFrame() { ++frames_; }
  /// A new nacelle-rt: its counters start at 0, and rates over the old one's would be
  /// differences of strangers.
  void forgetRt();
  /// Recording to `file` from now, or no more (`file` empty).
  void setRecording(const QString& file);
  QString recordingText() const;
  /// Once a frame: the texts, when they are due.
  void update(const RtConnection& rt, const TelemetryModel& telemetry);

 private:
  QLabel *state_, *loop_, *samples_, *fps_label_, *recording_;
  QElapsedTimer fps_clock_, recording_clock_, text_clock_;
  bool connected_shown_ = false;  ///< as the texts last said
  link::MachineState state_shown_ = link::MachineState::kDisabled;
  double commissioning_shown_ = 0.0;
  std::uint32_t homed_shown_ = 1;
  bool waiting_shown_ = false;
  int frames_ = 0;
  double fps_ = 0.0;
  double gui_cpu_ms_ = 0.0, gui_busy_ = 0.0;         ///< the GUI thread's CPU time, busy fraction
  std::array<std::uint64_t, 10> overrun_history_{};  ///< the RT's overrun count, once a second
  std::size_t overrun_index_ = 0;
};

}  // namespace nacelle::ui
