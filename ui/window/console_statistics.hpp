// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's benchmark mode (nacelle --stats-json FILE): what the operator's session cost
// the GUI thread, measured from inside: frames drawn, the thread's CPU time, and the event
// loop's latency (how late a 10 ms timer fires: what any click waits behind). Written as JSON
// once a second and when the console ends, with running totals and a latency histogram, so a
// bench reads any stretch of the session as the difference of two files. GUI thread.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <array>
#include <vector>

namespace nacelle::ui {

class ConsoleStatistics : public QObject {
  Q_OBJECT

 public:
  /// With a `file`, the figures so far are written there once a second.
  explicit ConsoleStatistics(const QString& file = QString(), QObject* parent = nullptr);

  /// One frame drawn (the 30 Hz tick of plots and view).
  void frame() { ++frames_; }
  /// JSON of the session so far into `file`; false if it cannot be written.
  bool write(const QString& file) const;

  /// Width of a latency histogram bin (ms); the last bin holds everything beyond.
  static constexpr double kBinMs = 0.25;
  static constexpr std::size_t kBins = 401;

 private:
  void probe();
  static double threadCpuMs();

  QTimer probe_, writer_;
  QElapsedTimer wall_, since_probe_;
  double cpu_start_ms_ = 0.0;
  std::uint64_t frames_ = 0;
  std::vector<float> loop_latency_ms_;
  std::array<std::uint64_t, kBins> histogram_{};
};

}  // namespace nacelle::ui
