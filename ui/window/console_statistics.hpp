#pragma once
// The console's benchmark mode (nacelle --stats-json FILE): what the operator's session cost
// the GUI thread, measured from inside: frames drawn, the thread's CPU time, and the event
// loop's latency (how late a 10 ms timer fires: what any click waits behind). Written as JSON
// when the console ends. GUI thread.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <vector>

namespace nacelle::ui {

class ConsoleStatistics : public QObject {
  Q_OBJECT

 public:
  explicit ConsoleStatistics(QObject* parent = nullptr);

  /// One frame drawn (the 30 Hz tick of plots and view).
  void frame() { ++frames_; }
  /// JSON of the session so far into `file`; false if it cannot be written.
  bool write(const QString& file) const;

 private:
  void probe();
  static double threadCpuMs();

  QTimer probe_;
  QElapsedTimer wall_, since_probe_;
  double cpu_start_ms_ = 0.0;
  std::uint64_t frames_ = 0;
  std::vector<float> loop_latency_ms_;
};

}  // namespace nacelle::ui
