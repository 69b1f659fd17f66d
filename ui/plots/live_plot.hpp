// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A rolling-window plot of telemetry channels (QCustomPlot). Samples arrive in batches, already
// sorted by time, into one ColumnEnvelope per channel (min/max per pixel column, kept as they
// come); the plot draws the columns, so a replot costs O(width), not O(samples). A gap in the
// sequence numbers breaks the line instead of drawing across missed samples. A hidden or paused
// plot draws nothing; an unchanged one is not redrawn. One unit per axis: channels of a second
// unit go on the right axis. Paused, the plot is for analysis: zoom and pan in time and value,
// a box zoom, and a cursor with every channel's value at its time. GUI thread only.

#include <QColor>
#include <QMargins>
#include <QString>
#include <QWidget>
#include <cstdint>
#include <vector>

#include "model/column_envelope.hpp"

class QCustomPlot;
class QCPLayer;
class QCPLayoutGrid;
class QCPRange;
class QCPItemStraightLine;
class QLabel;

namespace nacelle::ui {

class LivePlot : public QWidget {
  Q_OBJECT

 public:
  struct Channel {
    QString name;
    QColor colour;
    bool right = false;  ///< on the right axis, in the plot's second unit
  };

  LivePlot(const QString& title, const QString& unit, const std::vector<Channel>& channels,
           QWidget* parent = nullptr);
  /// Two units: the channels marked `right` are drawn against a right axis in `right_unit`.
  LivePlot(const QString& title, const QString& unit, const QString& right_unit,
           const std::vector<Channel>& channels, QWidget* parent = nullptr);

  /// The smallest value span an axis shows (its unit): a signal at rest is drawn flat, not
  /// magnified to its rounding noise.
  void setMinimumSpan(double left, double right = 0.0);
  /// The time axis's title; a stack of plots shows it under the last one only.
  void setTimeAxisTitleVisible(bool visible);
  /// A line of text over the plot's top right (empty: none), e.g. why a curve is zero.
  void setNote(const QString& note);
  QString note() const;

  /// One sample: time (s) and one value per channel.
  void append(double time, const double* values);
  /// Marks a break (missed samples) before the next sample.
  void appendGap(double time);
  /// Trims to the window and queues one replot, if the picture changed. Call once per GUI
  /// tick.
  void endBatch();
  /// Nothing moves: the plot is redrawn once in kRestFrames ticks (and not at all while what
  /// it would draw is what it shows): encoder noise scrolling by is not worth 30 Hz.
  void setResting(bool resting);
  bool resting() const { return resting_; }
  static constexpr int kRestFrames = 10;
  /// The narrowest a plot is drawn: axes, a few ticks and a legend on two lines.
  static constexpr int kMinimumWidth = 240;

  /// Columns per window: more than any plot is wide in pixels.
  static constexpr int kColumns = 2000;

  /// The time span shown (s); the columns are cut anew, so what was shown is cleared.
  void setWindow(double seconds);
  double window() const { return window_; }
  /// Paused: the picture stops, the data stay (zoom and pan in time and value, drawn from the
  /// columns at the zoom's own resolution); resumed: back to live.
  void setPaused(bool paused);
  /// Windows of data kept beyond the paused view while paused.
  static constexpr double kPausedWindows = 6.0;
  bool paused() const { return paused_; }
  /// Paused: the time span shown, relative to the pause (s; 0 = the newest sample then).
  void setTimeRange(double from, double to);
  /// Paused: a cursor at `t` (relative to the pause) with every channel's value there; NaN
  /// hides it.
  void setCursorTime(double t);
  /// The cursor's text ("t −1.250 s · F1 12.3 N · …"), empty when hidden.
  QString cursorText() const;
  /// Shows or hides a channel (also a click on its legend entry); a hidden channel's entry
  /// stays, struck through and dimmed.
  void setChannelVisible(int channel, bool visible);
  bool channelVisible(int channel) const;
  /// Pen width of a channel (px): the applied strategy drawn thicker than the shadows.
  void setChannelWidth(int channel, double width);
  /// Forgets every sample (a new nacelle-rt: its clock starts again at 0).
  void clear();

  int channelCount() const { return static_cast<int>(envelopes_.size()); }
  /// The channel's name as its legend shows it.
  QString channelName(int channel) const;
  /// Points held in the channel's graph: what is drawn (at most 2 per pixel column).
  int pointCount(int channel) const;
  /// Samples the channel's columns hold over the window.
  std::uint64_t sampleCount(int channel) const { return envelopes_[channel].samples(); }
  const ColumnEnvelope& envelope(int channel) const { return envelopes_[channel]; }
  /// Times the graphs were rebuilt from the columns (a hidden or unchanged plot is not).
  std::uint64_t redraws() const { return redraws_; }
  /// Times the live plot was painted again (a frame whose pixels did not change is not).
  std::uint64_t replots() const { return replots_; }
  /// One left and right margin for every plot of a stack: their time axes line up, and a
  /// paused cursor at one time stands at one x in all of them.
  static void alignTimeAxes(const std::vector<LivePlot*>& plots);
  /// The value axis's title when it is not a unit (a unit-less quantity: "δ, σ"); the cursor
  /// then shows numbers alone.
  void setValueAxisTitle(const QString& title);
  QCustomPlot* plot() { return plot_; }
  /// Replots now, synchronously (benchmarks, exports).
  void replotNow();
  bool exportImage(const QString& file);

 signals:
  /// The axis rect's margins changed at a layout (wider tick labels).
  void marginsChanged();
  /// The operator zoomed or panned the paused plot in time (relative to the pause).
  void timeRangeChanged(double from, double to);
  /// The operator moved the paused plot's cursor (NaN: left the plot).
  void cursorMoved(double t);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  // The constructor's parts: the look, the title row, the buffered graph layer and the live
  // interactions, the paused navigation (zoom, pan, cursor), the overlays, the channels.
  void styleAxes(const QString& unit, const QString& right_unit);
  void buildTitleRow(const QString& title);
  void setUpLayersAndInteractions();
  void connectPausedNavigation();
  void buildOverlays();
  void addChannels(const std::vector<Channel>& channels, const QString& right_unit);
  void afterLayout();
  /// The legend row on one line when the plot is wide enough for it, on two when not, so that
  /// a narrow plot is drawn narrower rather than cut.
  void fitLegend();
  void placeOverlays();
  std::vector<std::int32_t> pictureSignature() const;
  /// Graphs from the columns, and the axes to fit them.
  void redraw();
  /// The graphs from the columns of [from, to] (s), keys relative to `origin`; the value
  /// range of the visible channels on each axis (0 left, 1 right), `found` if any.
  void buildGraphs(double origin, double from, double to, QCPRange range[2], bool found[2]);
  void fitValueAxis(int axis, QCPRange values, bool found, bool force);
  /// The axis's range: `asked` widened to end on ticks, at least three of them, a label apart.
  void setTickedRange(int axis, const QCPRange& asked);
  void drawPaused();

  QCustomPlot* plot_;
  QCPLayer* graph_layer_ = nullptr;
  QCPLayoutGrid* title_row_ = nullptr;
  QMargins laid_out_margins_;
  std::vector<std::int32_t> drawn_signature_;
  bool resting_ = false;
  int rest_frame_ = 0;
  std::uint64_t replots_ = 0;
  double shown_low_[2] = {0.0, 0.0}, shown_high_[2] = {0.0, 0.0};  ///< of the channels drawn
  bool shown_found_[2] = {false, false};
  QString note_text_;
  bool full_replot_ = true;  ///< axes, legend or pens changed: not the graph layer alone
  std::vector<ColumnEnvelope> envelopes_;
  std::uint64_t drawn_revision_ = ~std::uint64_t{0}, redraws_ = 0;
  double window_ = 10.0;
  double latest_ = 0.0;
  double earliest_ = -1.0;  // time of the first sample kept, -1 before any
  bool paused_ = false;
  bool drawing_paused_ = false;
  double paused_latest_ = 0.0;  ///< the newest sample's time at the pause
  QLabel* badge_ = nullptr;
  QLabel* note_ = nullptr;
  QLabel* cursor_label_ = nullptr;
  QString cursor_text_;  ///< every channel's value on a line of its own (the label may share)
  QCPItemStraightLine* cursor_line_ = nullptr;
  double minimum_span_[2] = {0.0, 0.0};
  /// What fitValueAxis asked of each value axis, before its ends were put on ticks.
  double asked_lower_[2] = {0.0, 0.0}, asked_upper_[2] = {0.0, 0.0};
  int fitted_height_ = -1;  ///< the axis rect's height the ranges' ticks were spaced for
  bool two_axes_ = false;
  QString units_[2];
  double cursor_t_ = 0.0;
};

}  // namespace nacelle::ui
