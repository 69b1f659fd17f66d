// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/console_status_bar.hpp"

#include <QLabel>
#include <QStatusBar>
#include <ctime>

#include "connection/rt_connection.hpp"
#include "link/link_names.hpp"
#include "model/telemetry_model.hpp"
#include "window/restyle.hpp"

namespace nacelle::ui {

ConsoleStatusBar::ConsoleStatusBar(QStatusBar* bar, QObject* parent)
    : QObject(parent),
      state_(new QLabel(bar)),
      loop_(new QLabel(bar)),
      samples_(new QLabel(bar)),
      fps_label_(new QLabel(bar)),
      recording_(new QLabel(bar)) {
  recording_->setStyleSheet("color: #ef5350; font-weight: bold;");
  loop_->setToolTip("nacelle-rt's loop: rate, wake-up latency p99, overruns");
  samples_->setToolTip("Telemetry samples shown and missed by this window");
  // Recording first, where the eye lands: it was a child of the window, a few pixels at its
  // top left, never in the status bar.
  bar->addPermanentWidget(recording_);
  for (QLabel* l : {state_, loop_, samples_, fps_label_}) bar->addPermanentWidget(l);
  fps_clock_.start();
}

void ConsoleStatusBar::forgetRt() {
  overrun_history_.fill(0);
  overrun_index_ = 0;
}

void ConsoleStatusBar::setRecording(const QString& file) {
  if (file.isEmpty()) {
    recording_->clear();
    recording_->setToolTip(QString());
    return;
  }
  recording_clock_.start();
  recording_->setToolTip(QString("recording every sample to %1").arg(file));
}

QString ConsoleStatusBar::recordingText() const {
  return recording_->text();
}

void ConsoleStatusBar::update(const RtConnection& rt, const TelemetryModel& telemetry) {
  const link::Status& s = rt.status();
  if (fps_clock_.elapsed() > 1000) {
    const double wall_ms = static_cast<double>(fps_clock_.restart());
    fps_ = 1000.0 * frames_ / wall_ms;
    frames_ = 0;
    // The GUI thread's own CPU time over the wall time: its busy fraction.
    timespec cpu{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    const double cpu_ms =
        1e3 * static_cast<double>(cpu.tv_sec) + 1e-6 * static_cast<double>(cpu.tv_nsec);
    if (gui_cpu_ms_ > 0.0) gui_busy_ = (cpu_ms - gui_cpu_ms_) / wall_ms;
    gui_cpu_ms_ = cpu_ms;
    // Overruns over the last 10 s, a second at a time.
    overrun_history_[overrun_index_ % overrun_history_.size()] = s.overruns;
    ++overrun_index_;
  }
  // The texts once a second (and at once when the RT comes or goes, or the machine's state
  // changes: the bar never contradicts the Machine panel): figures that change every frame,
  // laid out and repainted 30 times a second, cost the GUI thread more than the plots at rest,
  // and nobody reads them that fast.
  if (rt.connected() == connected_shown_ && s.state == state_shown_ &&
      s.commissioning == commissioning_shown_ && s.homed == homed_shown_ &&
      rt.waiting() == waiting_shown_ && text_clock_.isValid() && text_clock_.elapsed() < 1000)
    return;
  waiting_shown_ = rt.waiting();
  commissioning_shown_ = s.commissioning;
  homed_shown_ = s.homed;
  connected_shown_ = rt.connected();
  state_shown_ = s.state;
  text_clock_.start();
  // Commissioning mode is said in every frame the bar shows: a robot at 10 % of its force
  // limit behaves unlike the one the operator knows.
  const bool commissioning = rt.connected() && (s.commissioning > 0.0 || s.homed == 0);
  state_->setText(
      !rt.connected() ? QString("RT LOST")
      : commissioning
          ? QString("RT %1 (pid %2)%3%4")
                .arg(link::stateName(s.state).data())
                .arg(rt.rtPid())
                .arg(s.homed == 0 ? " · NOT HOMED" : "")
                .arg(s.commissioning > 0.0
                         ? QString(" · COMMISSIONING %1 %").arg(100.0 * s.commissioning, 0, 'f', 0)
                         : QString())
          : QString("RT %1 (pid %2)").arg(link::stateName(s.state).data()).arg(rt.rtPid()));
  // A reply late by a quarter of a second: the console is not frozen, nacelle-rt is slow.
  if (rt.connected() && waiting_shown_)
    state_->setText(state_->text() + " · waiting for nacelle-rt…");
  restyle(state_, !rt.connected()                   ? "color: #ef5350; font-weight: bold;"
                  : commissioning || waiting_shown_ ? "color: #ffa726; font-weight: bold;"
                                                    : "");
  const std::size_t n = overrun_history_.size();
  // A count that went back belongs to another nacelle-rt (or a scribbled segment): the
  // recent count is then what this one has, never an unsigned difference across them.
  const std::uint64_t then = overrun_index_ >= n ? overrun_history_[overrun_index_ % n] : 0;
  const std::uint64_t recent = s.overruns >= then ? s.overruns - then : s.overruns;
  const bool realtime = (s.rt_flags & link::kRtAll) == link::kRtAll;
  // Red past 0.5 % of the cycles of the last 10 s overrun; amber when not real time.
  const bool overrunning = static_cast<double>(recent) > 0.005 * rt.rate() * 10.0;
  QString health = realtime ? QString("FIFO %1, CPU %2").arg(s.rt_priority).arg(s.rt_cpu)
                            : QString("NOT REAL TIME");
  loop_->setText(QString("%1 Hz, latency p99 %2 µs, %3 overruns (%4 in 10 s), lag %5 ms · %6")
                     .arg(rt.rate(), 0, 'f', 0)
                     .arg(s.wake_latency.p99, 0, 'f', 1)
                     .arg(s.overruns)
                     .arg(recent)
                     .arg(s.lag_ms, 0, 'f', 0)
                     .arg(health));
  restyle(loop_, !rt.connected() ? ""
                 : overrunning   ? "color: #ef5350; font-weight: bold;"
                 : !realtime     ? "color: #ffa726; font-weight: bold;"
                                 : "");
  loop_->setToolTip(
      realtime ? "nacelle-rt's loop: rate, wake-up latency p99, overruns, lag behind wall clock"
               : "nacelle-rt runs without SCHED_FIFO, CPU pinning or locked memory: expect late "
                 "cycles under load (start it as root, or with CAP_SYS_NICE and CAP_IPC_LOCK)");
  samples_->setText(
      QString("%1 samples, %2 missed").arg(telemetry.shown()).arg(telemetry.missed()));
  fps_label_->setText(
      QString("%1 fps, GUI %2 % busy").arg(fps_, 0, 'f', 0).arg(100.0 * gui_busy_, 0, 'f', 0));
  if (telemetry.recorder().recording()) {
    const qint64 seconds = recording_clock_.elapsed() / 1000;
    recording_->setText(QString("● REC %1:%2  %3 samples")
                            .arg(seconds / 60, 2, 10, QChar('0'))
                            .arg(seconds % 60, 2, 10, QChar('0'))
                            .arg(telemetry.recorder().samples()));
  }
}

}  // namespace nacelle::ui
