#pragma once
// A rolling-window plot of telemetry channels (QCustomPlot). Samples arrive in batches, already
// sorted by time; a gap in the sequence numbers becomes a NaN point so QCustomPlot breaks the
// line instead of drawing across missed samples. GUI thread only.

#include <QColor>
#include <QString>
#include <QWidget>
#include <vector>

class QCustomPlot;

namespace nacelle::ui {

class LivePlot : public QWidget {
  Q_OBJECT

 public:
  struct Channel {
    QString name;
    QColor colour;
  };

  LivePlot(const QString& title, const QString& unit, const std::vector<Channel>& channels,
           QWidget* parent = nullptr);

  /// One sample: time (s) and one value per channel.
  void append(double time, const double* values);
  /// Marks a break (missed samples) before the next sample.
  void appendGap(double time);
  /// Trims to the window and queues one replot. Call once per GUI tick.
  void endBatch();

  void setWindow(double seconds) { window_ = seconds; }
  double window() const { return window_; }
  void setPaused(bool paused) { paused_ = paused; }
  bool paused() const { return paused_; }
  void setChannelVisible(int channel, bool visible);
  /// Pen width of a channel (px): the applied strategy drawn thicker than the shadows.
  void setChannelWidth(int channel, double width);
  void clear();

  /// Points held in the channel's graph (for tests and the status of the plot).
  int pointCount(int channel) const;
  QCustomPlot* plot() { return plot_; }
  /// Replots now, synchronously (benchmarks, exports).
  void replotNow();
  bool exportImage(const QString& file);

 private:
  QCustomPlot* plot_;
  double window_ = 10.0;
  double latest_ = 0.0;
  double earliest_ = -1.0;  // time of the first sample kept, -1 before any
  bool paused_ = false;
};

}  // namespace nacelle::ui
