// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/live_plot.hpp"

#include <QLabel>
#include <QMouseEvent>
#include <QSvgGenerator>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>

#include <qcustomplot.h>

#include "plots/plot_style.hpp"

namespace nacelle::ui {
namespace {

/// The step of value ticks `fraction` of the axis apart at least: the smallest of 1, 2, 2.5 and
/// 5 × 10ⁿ that is not less.
double niceStepAtLeast(double least) {
  least = std::max(least, 1e-300);
  const double decade = std::pow(10.0, std::floor(std::log10(least)));
  for (const double mantissa : {1.0, 2.0, 2.5, 5.0})
    if (mantissa * decade >= least * (1.0 - 1e-9)) return mantissa * decade;
  return 10.0 * decade;
}

/// The next nice step above `step` (1, 2, 2.5, 5 × 10ⁿ).
double niceStepAbove(double step) {
  return niceStepAtLeast(step * (1.0 + 1e-6));
}

/// Value ticks a label apart at least, whatever the plot's height. On a range the plot fitted
/// (fit()), the step it fitted the range's ends to; on any other (a paused zoom or pan), the
/// smallest nice step that leaves `fraction` of the axis between two ticks.
class SpacedTicker : public QCPAxisTicker {
 public:
  double fraction() const { return fraction_; }
  void setFraction(double fraction) { fraction_ = fraction; }
  void fit(const QCPRange& range, double step) {
    fitted_ = range;
    fitted_step_ = step;
  }

 protected:
  double getTickStep(const QCPRange& range) override {
    if (fitted_step_ > 0.0 && range == fitted_) return fitted_step_;
    return niceStepAtLeast(range.size() * fraction_);
  }

 private:
  double fraction_ = 0.3;
  QCPRange fitted_;
  double fitted_step_ = 0.0;
};

}  // namespace

LivePlot::LivePlot(const QString& title, const QString& unit, const std::vector<Channel>& channels,
                   QWidget* parent)
    : LivePlot(title, unit, QString(), channels, parent) {}

LivePlot::LivePlot(const QString& title, const QString& unit, const QString& right_unit,
                   const std::vector<Channel>& channels, QWidget* parent)
    : QWidget(parent), plot_(new QCustomPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);
  setMinimumHeight(90);  // five of them fit a 768-pixel screen
  // Not the width of the legend's row: a wider left column gives the plots less width (the
  // legend then wraps) instead of the plots' scroll area cutting off their right side.
  plot_->setMinimumWidth(kMinimumWidth);
  two_axes_ = !right_unit.isEmpty();
  units_[0] = unit;
  units_[1] = right_unit;

  styleAxes(unit, right_unit);
  buildTitleRow(title);
  setUpLayersAndInteractions();
  connectPausedNavigation();
  buildOverlays();
  addChannels(channels, right_unit);
  plot_->installEventFilter(this);  // the pointer leaving hides the cursor
}

void LivePlot::styleAxes(const QString& unit, const QString& right_unit) {
  plot_->setBackground(kPlotBackground);
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis, plot_->yAxis2}) styleAxis(axis);
  plot_->yAxis2->grid()->setVisible(false);  // one grid: the left axis's
  // A plot may be 90 px high: as many value ticks as its height has room for (afterLayout), not a
  // column of overlapping labels.
  for (QCPAxis* axis : {plot_->yAxis, plot_->yAxis2}) {
    axis->setTicker(QSharedPointer<QCPAxisTicker>(new SpacedTicker));
    axis->setTickLabelFont(QFont(font().family(), 8));  // the legend's size: more ticks fit
  }
  plot_->xAxis->setLabel("seconds before now");
  // The axes carry the unit alone: a title beside it did not fit a 100-pixel plot
  // ("acking error (mm, mm,"). The title leads the legend row instead.
  plot_->yAxis->setLabel(unit);
  if (two_axes_) {
    plot_->yAxis2->setVisible(true);
    plot_->yAxis2->setLabel(right_unit);
  }
}

/// The legend in the title row, with the title first.
void LivePlot::buildTitleRow(const QString& title) {
  const QColor foreground = kPlotForeground;
  // The legend in a row of its own above the data, the title first: it covers neither the
  // curves nor the right axis. The rest of the row holds the note and the PAUSED badge.
  plot_->legend->setVisible(true);
  plot_->axisRect()->insetLayout()->take(plot_->legend);
  title_row_ = new QCPLayoutGrid;
  plot_->plotLayout()->insertRow(0);
  plot_->plotLayout()->addElement(0, 0, title_row_);
  plot_->plotLayout()->setRowStretchFactor(0, 0.001);
  plot_->plotLayout()->setRowSpacing(0);
  title_row_->setMargins(QMargins(0, 0, 0, 0));
  title_row_->addElement(0, 0, plot_->legend);
  title_row_->addElement(0, 1, new QCPLayoutElement(plot_));  // the room right of the legend
  title_row_->setColumnStretchFactors({0.001, 1.0});
  plot_->legend->setBrush(Qt::NoBrush);
  plot_->legend->setBorderPen(Qt::NoPen);
  plot_->legend->setTextColor(foreground);
  plot_->legend->setFont(QFont(font().family(), 8));
  plot_->legend->setMargins(QMargins(2, 1, 2, 0));
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->legend->setWrap(0);
  plot_->legend->setRowSpacing(0);
  plot_->legend->setColumnSpacing(4);
  auto* heading = new QCPTextElement(plot_, title, QFont(font().family(), 8, QFont::Bold));
  heading->setTextColor(foreground);
  heading->setMargins(QMargins(4, 0, 6, 0));
  plot_->legend->addElement(heading);
  heading->setLayer(plot_->legend->layer());
}

void LivePlot::setUpLayersAndInteractions() {
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->axisRect()->setRangeZoom(Qt::Vertical);
  plot_->axisRect()->setRangeDrag(Qt::Vertical);
  plot_->axisRect()->setRangeZoomAxes({plot_->xAxis}, {plot_->yAxis, plot_->yAxis2});
  plot_->axisRect()->setRangeDragAxes({plot_->xAxis}, {plot_->yAxis, plot_->yAxis2});
  // Thousands of points a tick: no antialiasing, cosmetic pens.
  plot_->setNotAntialiasedElements(QCP::aeAll);
  // Clicking a legend entry hides its channel, and the entry reads as off (struck through,
  // dimmed); a second click shows it again. No selection box: legend items are not selectable.
  connect(plot_, &QCustomPlot::legendClick, this,
          [this](QCPLegend*, QCPAbstractLegendItem* item, QMouseEvent*) {
            auto* entry = qobject_cast<QCPPlottableLegendItem*>(item);
            if (entry == nullptr) return;
            for (int i = 0; i < plot_->graphCount(); ++i)
              if (plot_->graph(i) == entry->plottable()) setChannelVisible(i, !channelVisible(i));
          });
  // A click on the plot takes the keyboard from a text field: P then pauses, not types.
  plot_->setFocusPolicy(Qt::ClickFocus);
  // After each layout: the overlays in the title row, the ticks to the height, the margins
  // shared with the other plots of the stack.
  connect(plot_, &QCustomPlot::afterLayout, this, &LivePlot::afterLayout);
  // The graphs on a buffered layer of their own: with the x axis fixed at "seconds ago" and the
  // y range changed only when the data leave it, most frames repaint that layer alone, not the
  // axes, ticks, labels and legend.
  plot_->addLayer("graphs", plot_->layer("main"), QCustomPlot::limAbove);
  graph_layer_ = plot_->layer("graphs");
  graph_layer_->setMode(QCPLayer::lmBuffered);
  plot_->xAxis->setRange(-window_, 0.0);
}

void LivePlot::connectPausedNavigation() {
  // Paused, every zoom or pan in time redraws the columns it shows, at its own resolution,
  // and the other plots follow (one time axis for all).
  connect(plot_->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
          [this](const QCPRange& range) {
            if (paused_ && !drawing_paused_) {
              drawing_paused_ = true;
              drawPaused();
              drawing_paused_ = false;
              emit timeRangeChanged(range.lower, range.upper);
            }
          });
  // Paused: Shift+drag draws a box to zoom into; a plain drag pans.
  plot_->setSelectionRectMode(QCP::srmNone);
  connect(plot_, &QCustomPlot::mousePress, this, [this](QMouseEvent* event) {
    plot_->setSelectionRectMode(paused_ && (event->modifiers() & Qt::ShiftModifier) ? QCP::srmZoom
                                                                                    : QCP::srmNone);
  });
  // Paused: a double click shows the window at the pause again.
  connect(plot_, &QCustomPlot::mouseDoubleClick, this, [this](QMouseEvent*) {
    if (!paused_) return;
    setTimeRange(-window_, 0.0);
    // The value axes fit the data shown, as live: not the minimum span around nothing.
    for (int axis = 0; axis < (two_axes_ ? 2 : 1); ++axis)
      fitValueAxis(axis, QCPRange(shown_low_[axis], shown_high_[axis]), shown_found_[axis], true);
    plot_->replot(QCustomPlot::rpQueuedReplot);
  });
  connect(plot_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* event) {
    if (!paused_) return;
    const double t = plot_->axisRect()->rect().contains(event->pos())
                         ? plot_->xAxis->pixelToCoord(event->pos().x())
                         : std::numeric_limits<double>::quiet_NaN();
    setCursorTime(t);
    emit cursorMoved(t);
  });
  plot_->setMouseTracking(true);  // the cursor follows a pointer with no button held
}

void LivePlot::buildOverlays() {
  cursor_line_ = new QCPItemStraightLine(plot_);
  cursor_line_->setPen(QPen(QColor(255, 235, 59, 200), 1, Qt::DashLine));
  cursor_line_->setVisible(false);
  cursor_label_ = new QLabel(plot_);
  cursor_label_->setObjectName("plotCursor");
  cursor_label_->setStyleSheet(
      "QLabel { background: rgba(20, 22, 26, 230); color: #e0e0e0; border: 1px solid #fdd835;"
      " padding: 2px 4px; font-size: 8pt; }");
  cursor_label_->setAttribute(Qt::WA_TransparentForMouseEvents);
  cursor_label_->hide();
  // Short enough for the narrowest plot; the gestures are in the plot's tooltip.
  badge_ = new QLabel("PAUSED · P: live", plot_);
  badge_->setObjectName("pausedBadge");
  badge_->setStyleSheet(
      "QLabel { background: rgba(255, 167, 38, 220); color: black; font-weight: bold;"
      " font-size: 8pt; padding: 1px 6px; border-radius: 3px; }");
  badge_->setToolTip(
      "Paused: wheel zooms, drag pans, Shift+drag zooms to a box, double-click shows the whole "
      "window; the cursor shows every value. P returns to live.");
  badge_->adjustSize();
  badge_->hide();
  note_ = new QLabel(plot_);
  note_->setObjectName("plotNote");
  note_->setStyleSheet(
      "QLabel { background: rgba(30, 32, 36, 210); color: #b0bec5; font-size: 8pt;"
      " padding: 1px 4px; }");
  note_->hide();
}

void LivePlot::addChannels(const std::vector<Channel>& channels, const QString& right_unit) {
  for (const Channel& c : channels) {
    QCPGraph* graph =
        plot_->addGraph(plot_->xAxis, c.right && two_axes_ ? plot_->yAxis2 : plot_->yAxis);
    graph->setLayer(graph_layer_);
    // The right axis's channels say so; the rest are on the left, in its unit.
    graph->setName(two_axes_ && c.right ? QString("%1 (%2, right)").arg(c.name, right_unit)
                                        : c.name);
    QPen pen(c.colour);
    pen.setCosmetic(true);
    graph->setPen(pen);
    graph->setAdaptiveSampling(true);
    envelopes_.emplace_back(window_ / kColumns);
  }
}

bool LivePlot::eventFilter(QObject* watched, QEvent* event) {
  if (watched == plot_ && event->type() == QEvent::Leave && paused_) {
    setCursorTime(std::numeric_limits<double>::quiet_NaN());
    emit cursorMoved(std::numeric_limits<double>::quiet_NaN());
  }
  return QWidget::eventFilter(watched, event);
}

void LivePlot::resizeEvent(QResizeEvent* event) {
  fitLegend();
  QWidget::resizeEvent(event);
}

void LivePlot::fitLegend() {
  QCPLegend* legend = plot_->legend;
  const int before = legend->wrap();
  // The title row spans the plot's width; the note and the PAUSED badge share it. The badge's
  // room is kept whether paused or not: it covered the legend's last entries ("n4"), and a
  // legend that wrapped at the pause would move the data.
  const int room = width() - 16 - badge_->width() - 6;
  // As many entries a line as fit, the title first: one line on a wide plot.
  int wrap = legend->elementCount();
  for (;; --wrap) {
    legend->setWrap(wrap == legend->elementCount() ? 0 : wrap);
    legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, true);
    if (wrap == 1 || legend->minimumOuterSizeHint().width() <= room) break;
  }
  // Time ticks ~90 px apart: a narrow plot's labels do not run into each other.
  const int ticks = std::clamp(width() / 90, 2, 5);
  if (legend->wrap() == before && plot_->xAxis->ticker()->tickCount() == ticks) return;
  plot_->xAxis->ticker()->setTickCount(ticks);
  full_replot_ = true;
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void LivePlot::afterLayout() {
  placeOverlays();
  // Value ticks a label apart (with a little air), never overlapping: at 1366 × 768 and at
  // 150 % a plot's axis rect is 45-120 px high, and the smallest keep one or two ticks.
  const double line = QFontMetrics(plot_->yAxis->tickLabelFont()).height();
  const double fraction = std::min(0.5, 1.05 * line / std::max(1, plot_->axisRect()->height()));
  auto* ticker = static_cast<SpacedTicker*>(plot_->yAxis->ticker().data());
  if (std::abs(ticker->fraction() - fraction) > 0.02 * fraction) {
    for (QCPAxis* axis : {plot_->yAxis, plot_->yAxis2})
      static_cast<SpacedTicker*>(axis->ticker().data())->setFraction(fraction);
    full_replot_ = true;
    plot_->replot(QCustomPlot::rpQueuedReplot);
  }
  // The fitted ranges end on ticks spaced for a height: a new height fits them again. The
  // smallest plots (a 22-30 px axis rect at 1366 × 768 and at 150 %) take smaller tick labels:
  // three 8-pt labels a line apart need 28 px.
  if (plot_->axisRect()->height() != fitted_height_) {
    fitted_height_ = plot_->axisRect()->height();
    int points = 8;
    while (points > 6 &&
           2.1 * QFontMetrics(QFont(font().family(), points)).height() > fitted_height_)
      --points;
    if (plot_->yAxis->tickLabelFont().pointSize() != points)
      for (QCPAxis* axis : {plot_->yAxis, plot_->yAxis2})
        axis->setTickLabelFont(QFont(font().family(), points));
    for (int axis = 0; axis < (two_axes_ ? 2 : 1); ++axis)
      if (asked_upper_[axis] > asked_lower_[axis])
        setTickedRange(axis, QCPRange(asked_lower_[axis], asked_upper_[axis]));
    plot_->replot(QCustomPlot::rpQueuedReplot);
  }
  const QMargins margins = plot_->axisRect()->margins();
  if (margins != laid_out_margins_) {
    laid_out_margins_ = margins;
    emit marginsChanged();
  }
}

void LivePlot::placeOverlays() {
  const QRect row = title_row_->outerRect();
  const QRect r = plot_->axisRect()->rect();
  // The title row, right-aligned to the data's right edge: the badge last, the note before it.
  int right = r.right();
  if (!badge_->isHidden()) {
    badge_->move(right - badge_->width() + 1, row.top() + (row.height() - badge_->height()) / 2);
    right -= badge_->width() + 6;
  }
  if (note_text_.isEmpty()) return;
  const int room = std::max(0, right - plot_->legend->outerRect().right() - 6);
  // A note with no room beside the legend (a narrow plot) is not drawn over the legend's
  // entries: the plot's tooltip still holds it.
  const bool fits = room >= note_->fontMetrics().averageCharWidth() * 14 + 10;  // ~a dozen letters
  plot_->setToolTip(fits ? QString() : note_text_);
  note_->setVisible(fits);
  if (!fits) return;
  const QString shown =
      note_->fontMetrics().elidedText(note_text_, Qt::ElideRight, std::max(0, room - 10));
  if (note_->text() != shown) note_->setText(shown);
  note_->adjustSize();
  note_->move(std::max(0, right - note_->width() + 1),
              row.top() + (row.height() - note_->height()) / 2);
}

void LivePlot::alignTimeAxes(const std::vector<LivePlot*>& plots) {
  if (plots.empty()) return;
  auto* group = new QCPMarginGroup(plots.front()->plot_);
  for (LivePlot* p : plots) {
    p->plot_->axisRect()->setMarginGroup(QCP::msLeft | QCP::msRight, group);
    // One plot's wider labels widen every plot's margin: the others lay out again.
    for (LivePlot* other : plots)
      if (other != p)
        connect(p, &LivePlot::marginsChanged, other, [other] {
          other->full_replot_ = true;
          other->plot_->replot(QCustomPlot::rpQueuedReplot);
        });
  }
}

void LivePlot::setTimeAxisTitleVisible(bool visible) {
  plot_->xAxis->setLabel(visible ? "seconds before now" : QString());
  full_replot_ = true;
}

void LivePlot::setValueAxisTitle(const QString& title) {
  units_[0].clear();
  plot_->yAxis->setLabel(title);
  full_replot_ = true;
}

void LivePlot::setMinimumSpan(double left, double right) {
  minimum_span_[0] = left;
  minimum_span_[1] = right;
  full_replot_ = true;
}

void LivePlot::setNote(const QString& note) {
  if (note_text_ == note) return;
  note_text_ = note;
  note_->setToolTip(note);
  note_->setText(note);
  note_->setVisible(!note.isEmpty());
  placeOverlays();
}

QString LivePlot::note() const {
  return note_text_;
}

void LivePlot::setWindow(double seconds) {
  window_ = seconds;
  plot_->xAxis->setRange(-window_, 0.0);
  for (ColumnEnvelope& e : envelopes_) e.reset(window_ / kColumns);
  for (int i = 0; i < plot_->graphCount(); ++i) plot_->graph(i)->data()->clear();
  earliest_ = -1.0;
}

void LivePlot::append(double time, const double* values) {
  if (earliest_ < 0.0 || time < earliest_) earliest_ = time;
  latest_ = time;
  for (std::size_t i = 0; i < envelopes_.size(); ++i) envelopes_[i].append(time, values[i]);
}

void LivePlot::appendGap(double) {
  for (ColumnEnvelope& e : envelopes_) e.appendGap();
}

void LivePlot::endBatch() {
  // Paused, the data stay for analysis: what was shown at the pause, while the live edge is
  // less than kPausedWindows windows ahead of it.
  const double start = paused_
                           ? std::min(paused_latest_ - window_, latest_ - kPausedWindows * window_)
                           : latest_ - window_;
  for (ColumnEnvelope& e : envelopes_) e.trimBefore(start);
  // Nothing to draw for nobody: another tab, a collapsed dock, a paused plot.
  // (The plot, not this wrapper: a child that covers its parent leaves the parent no region.)
  if (paused_ || !isVisible() || plot_->visibleRegion().isEmpty()) return;
  std::uint64_t revision = 0;
  for (const ColumnEnvelope& e : envelopes_) revision += e.revision();
  if (revision == drawn_revision_) return;
  // At rest, a frame in kRestFrames: what scrolls by is flat or noise.
  if (resting_ && !full_replot_ && ++rest_frame_ % kRestFrames != 0) return;
  drawn_revision_ = revision;
  redraw();
}

void LivePlot::setResting(bool resting) {
  resting_ = resting;
}

std::vector<std::int32_t> LivePlot::pictureSignature() const {
  // Per pixel column of the data, the rows each visible channel's line covers there: two
  // frames with equal signatures paint the same pixels. The two leftmost columns are left out:
  // where the oldest sample falls moves by a pixel as the window scrolls, even on a flat line.
  const QRect r = plot_->axisRect()->rect();
  const int first = r.left() + 2;
  const int columns = std::max(0, r.right() - first + 1);
  std::vector<std::int32_t> signature{r.left(), r.top(), r.width(), r.height()};
  std::vector<std::int32_t> low, high;
  for (int i = 0; i < plot_->graphCount(); ++i) {
    const QCPGraph* graph = plot_->graph(i);
    if (!graph->visible()) {
      signature.push_back(-1);
      continue;
    }
    low.assign(static_cast<std::size_t>(columns), std::numeric_limits<std::int32_t>::max());
    high.assign(static_cast<std::size_t>(columns), std::numeric_limits<std::int32_t>::min());
    const QCPAxis* values = graph->valueAxis();
    bool joined = false;  // a line from the previous point (none after a gap)
    double x0 = 0.0, y0 = 0.0;
    for (const QCPGraphData& d : *graph->data()) {
      if (!std::isfinite(d.value)) {
        joined = false;
        continue;
      }
      const double x = plot_->xAxis->coordToPixel(d.key), y = values->coordToPixel(d.value);
      const double from_x = joined ? x0 : x, from_y = joined ? y0 : y;
      const auto c0 = std::lround(std::min(from_x, x)) - first;
      const auto c1 = std::lround(std::max(from_x, x)) - first;
      const auto top = static_cast<std::int32_t>(std::lround(std::min(from_y, y)));
      const auto bottom = static_cast<std::int32_t>(std::lround(std::max(from_y, y)));
      for (auto c = std::max(0L, c0); c <= std::min<long>(c1, columns - 1); ++c) {
        low[static_cast<std::size_t>(c)] = std::min(low[static_cast<std::size_t>(c)], top);
        high[static_cast<std::size_t>(c)] = std::max(high[static_cast<std::size_t>(c)], bottom);
      }
      x0 = x;
      y0 = y;
      joined = true;
    }
    signature.insert(signature.end(), low.begin(), low.end());
    signature.insert(signature.end(), high.begin(), high.end());
  }
  return signature;
}

void LivePlot::buildGraphs(double origin, double from, double to, QCPRange range[2],
                           bool found[2]) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  found[0] = found[1] = false;
  QVector<QCPGraphData> points;
  // The model keeps kColumns per window; the plot draws one group of them per pixel column.
  const int pixels = std::max(50, plot_->axisRect()->width());
  const double span = std::max(to - from, 1e-6);
  const int columns_shown = static_cast<int>(std::ceil(span / (window_ / kColumns)));
  const int group = std::max(1, (columns_shown + pixels - 1) / pixels);
  for (int i = 0; i < plot_->graphCount(); ++i) {
    const ColumnEnvelope& e = envelopes_[static_cast<std::size_t>(i)];
    const int axis = plot_->graph(i)->valueAxis() == plot_->yAxis2 ? 1 : 0;
    points.clear();
    const auto& columns = e.columns();
    // The columns of [from, to] only (all of them when live), one pixel's margin each side.
    std::size_t k = 0;
    while (k < columns.size() && columns[k].t_last < from - span / pixels) ++k;
    for (; k < columns.size() && columns[k].t_first <= to + span / pixels;) {
      // Merge up to `group` columns of one pixel, never across a gap.
      ColumnEnvelope::Column c = columns[k];
      const std::int64_t pixel = c.index / group;
      std::size_t next = k + 1;
      for (; next < columns.size() && columns[next].index / group == pixel &&
             !columns[next].gap_before;
           ++next) {
        const ColumnEnvelope::Column& m = columns[next];
        c.min = std::min(c.min, m.min);
        c.max = std::max(c.max, m.max);
        c.last = m.last;
        c.t_last = m.t_last;
        c.samples += m.samples;
      }
      k = next;
      if (c.gap_before) points.append(QCPGraphData(c.t_first - origin, nan));
      const double t = 0.5 * (c.t_first + c.t_last) - origin;
      // Both extremes at the column's time, in the order the signal went: a rising column
      // draws min then max, a falling one max then min.
      const bool rising = c.first <= c.last;
      points.append(QCPGraphData(c.samples == 1 ? c.t_first - origin : t, rising ? c.min : c.max));
      if (c.samples > 1) points.append(QCPGraphData(t, rising ? c.max : c.min));
      if (plot_->graph(i)->visible()) {
        if (!found[axis]) range[axis] = QCPRange(c.min, c.max);
        range[axis].expand(QCPRange(c.min, c.max));
        found[axis] = true;
      }
    }
    plot_->graph(i)->data()->set(points, true);
  }
  for (int axis = 0; axis < 2; ++axis) {
    shown_low_[axis] = range[axis].lower;
    shown_high_[axis] = range[axis].upper;
    shown_found_[axis] = found[axis];
  }
}

void LivePlot::fitValueAxis(int axis, QCPRange values, bool found, bool force) {
  QCPAxis* value_axis = axis == 0 ? plot_->yAxis : plot_->yAxis2;
  if (!found) values = QCPRange(-0.5 * minimum_span_[axis], 0.5 * minimum_span_[axis]);
  // A signal at rest is drawn flat within the minimum span, not magnified to its noise.
  if (values.size() < minimum_span_[axis]) {
    const double centre = values.center(), half = 0.5 * minimum_span_[axis];
    values = QCPRange(centre - half, centre + half);
  }
  if (values.size() <= 0.0) values = QCPRange(values.lower - 1.0, values.upper + 1.0);
  // The y range follows the values at once when they leave it, and shrinks only when they use
  // less than half of what was asked for (not of the range shown, which ends on ticks and may
  // be wider): a steady range lets a frame repaint the graphs alone.
  const QCPRange shown = value_axis->range();
  const QCPRange asked(asked_lower_[axis], asked_upper_[axis]);
  const double pad = std::max(1e-12, 0.08 * values.size());
  const bool outside = values.lower < shown.lower || values.upper > shown.upper;
  const bool loose = values.size() + 2 * pad < 0.5 * asked.size();
  if (outside && !force) {
    // Growing, with a quarter of headroom on the side that grew: a signal that rises through a
    // move re-lays out the axes (ticks, labels, margins: a full replot) a few times, not at
    // every frame.
    const double headroom = 0.25 * std::max(values.size(), asked.size());
    setTickedRange(axis,
                   QCPRange(values.lower < shown.lower ? values.lower - headroom : asked.lower,
                            values.upper > shown.upper ? values.upper + headroom : asked.upper));
  } else if (loose || force) {
    // No pad: the ends on ticks and half a label beyond them are the room around the data.
    setTickedRange(axis, values);
  }
}

void LivePlot::setTickedRange(int axis, const QCPRange& asked) {
  asked_lower_[axis] = asked.lower;
  asked_upper_[axis] = asked.upper;
  QCPAxis* value_axis = axis == 0 ? plot_->yAxis : plot_->yAxis2;
  // Three labelled ticks at least, however small the plot: a step chosen from the range alone
  // (≥ a fraction of it) leaves one or two ticks inside whenever it rounds up to near the
  // range's size. So the range is widened to end on ticks instead: the smallest nice step
  // whose ticks around `asked` are no more than fit the height a label apart, and half a label
  // beyond the end ticks, so that their labels stay inside the axis rect (not over the legend
  // row above nor the time axis's labels below). The widened range changes only when `asked`
  // does, so a steady range still costs no full replot.
  const double line = QFontMetrics(value_axis->tickLabelFont()).height();
  const double height = std::max(1, plot_->axisRect()->height());
  // px beyond each end tick: half a label and a pixel, less in the smallest plots (their end
  // labels then reach a little past the rect rather than the ticks overlapping).
  const double end = std::clamp(0.5 * (height - 2.0 * 1.05 * line), 0.0, 0.5 * line + 1.0);
  const int most = std::max(2, static_cast<int>((height - 2.0 * end) / (1.05 * line)));
  double step = niceStepAtLeast(asked.size() / most);
  auto intervals = [&](double s) {
    return static_cast<int>(std::ceil(asked.upper / s - 1e-9) - std::floor(asked.lower / s + 1e-9));
  };
  while (intervals(step) > most) step = niceStepAbove(step);
  const double first = std::floor(asked.lower / step + 1e-9) * step;
  const int k = std::max(2, intervals(step));
  const double last = first + k * step;
  const double beyond = end * (last - first) / std::max(1.0, height - 2.0 * end);
  const QCPRange range(first - beyond, last + beyond);
  static_cast<SpacedTicker*>(value_axis->ticker().data())->fit(range, step);
  if (value_axis->range() == range) return;
  value_axis->setRange(range);
  full_replot_ = true;
}

void LivePlot::redraw() {
  ++redraws_;
  if (paused_) return drawPaused();
  const double start = latest_ - window_;
  const double span = std::min(window_, std::max(latest_ - std::max(start, earliest_), 1e-3));
  QCPRange range[2];
  bool found[2];
  buildGraphs(latest_, latest_ - span, latest_, range, found);
  // Until a whole window has come, show what there is rather than an empty past.
  if (plot_->xAxis->range().lower != -span) {
    plot_->xAxis->setRange(-span, 0.0);
    full_replot_ = true;
  }
  const bool force = full_replot_;
  fitValueAxis(0, range[0], found[0], force);
  if (two_axes_) fitValueAxis(1, range[1], found[1], force);
  // A frame that would paint the pixels already shown costs no replot: a flat line
  // scrolling, a disabled robot's zeros.
  std::vector<std::int32_t> signature = pictureSignature();
  if (!full_replot_ && signature == drawn_signature_) return;
  drawn_signature_ = std::move(signature);
  ++replots_;
  if (full_replot_) {
    full_replot_ = false;
    plot_->replot(QCustomPlot::rpQueuedReplot);
  } else {
    graph_layer_->replot();
  }
}

void LivePlot::setPaused(bool paused) {
  if (paused == paused_) return;
  paused_ = paused;
  if (paused) {
    paused_latest_ = latest_;
    // Zoom and pan in time as well as in value; the view is redrawn from the columns.
    plot_->axisRect()->setRangeZoom(Qt::Horizontal | Qt::Vertical);
    plot_->axisRect()->setRangeDrag(Qt::Horizontal | Qt::Vertical);
    badge_->show();
    badge_->raise();
    placeOverlays();

    drawPaused();
  } else {
    plot_->axisRect()->setRangeZoom(Qt::Vertical);
    plot_->axisRect()->setRangeDrag(Qt::Vertical);
    plot_->setSelectionRectMode(QCP::srmNone);
    badge_->hide();
    placeOverlays();
    setCursorTime(std::numeric_limits<double>::quiet_NaN());
    full_replot_ = true;
    drawn_revision_ = ~std::uint64_t{0};
    redraw();
  }
}

void LivePlot::drawPaused() {
  drawn_signature_.clear();  // live again, the first frame repaints
  // Times relative to the pause; the x range is the operator's.
  const QCPRange x = plot_->xAxis->range();
  QCPRange range[2];
  bool found[2];
  buildGraphs(paused_latest_, paused_latest_ + x.lower, paused_latest_ + x.upper, range, found);
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void LivePlot::setTimeRange(double from, double to) {
  if (!paused_ || !(to > from)) return;
  const QCPRange now = plot_->xAxis->range();
  if (now.lower == from && now.upper == to) return;
  plot_->xAxis->setRange(from, to);  // redraws through rangeChanged
}

void LivePlot::setCursorTime(double t) {
  if (!paused_ || !std::isfinite(t)) {
    if (cursor_label_->isHidden() && !cursor_line_->visible()) return;
    cursor_label_->hide();
    cursor_label_->clear();
    cursor_line_->setVisible(false);
    plot_->replot(QCustomPlot::rpQueuedReplot);
    return;
  }
  cursor_t_ = t;
  cursor_line_->point1->setCoords(t, 0.0);
  cursor_line_->point2->setCoords(t, 1.0);
  cursor_line_->setVisible(true);
  // Each channel's value in the column under the cursor (its last sample there); a column
  // whose samples spread shows their span.
  const double tolerance = 2.0 * window_ / kColumns +
                           plot_->xAxis->range().size() / std::max(50, plot_->axisRect()->width());
  QStringList lines{QString("t %1 s").arg(t, 0, 'f', 3)};
  for (int i = 0; i < plot_->graphCount(); ++i) {
    if (!plot_->graph(i)->visible()) continue;
    const ColumnEnvelope::Column* c =
        envelopes_[static_cast<std::size_t>(i)].nearest(paused_latest_ + t, tolerance);
    const QString unit = units_[plot_->graph(i)->valueAxis() == plot_->yAxis2 ? 1 : 0];
    const QString name = plot_->graph(i)->name().section(" (", 0, 0);
    if (c == nullptr) {
      lines << QString("%1 —").arg(name);
      continue;
    }
    // Three digits at the scale of the axis: 0.012 mm, 143 N; not 1e-14 of rounding noise.
    const double span = plot_->graph(i)->valueAxis()->range().size();
    const int decimals =
        std::clamp(2 - static_cast<int>(std::floor(std::log10(std::max(span, 1e-12)))), 0, 6);
    const double shown = std::abs(c->last) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : c->last;
    lines << QString("%1 %2 %3").arg(name).arg(shown, 0, 'f', decimals).arg(unit).trimmed();
  }
  cursor_text_ = lines.join("\n");
  // Inside the data's rect, never over the axes' labels: a plot 30-50 px high has room for two
  // or three lines, so the channels share lines, and a line too long for the rect is elided.
  const QRect r = plot_->axisRect()->rect();
  const QFontMetrics metrics = cursor_label_->fontMetrics();
  const int frame = 8;  // the label's padding and border, both sides
  const int rows = std::max<int>(1, (r.height() - 4 - frame) / metrics.height());
  const int per_row = static_cast<int>((lines.size() + rows - 1) / rows);
  QStringList shown;
  for (qsizetype i = 0; i < lines.size(); i += per_row)
    shown << metrics.elidedText(lines.mid(i, per_row).join("   "), Qt::ElideRight,
                                std::max(0, r.width() - 4 - 2 * frame));
  cursor_label_->setText(shown.join("\n"));
  cursor_label_->adjustSize();
  cursor_label_->resize(std::min(cursor_label_->width(), r.width() - 4),
                        std::min(cursor_label_->height(), r.height() - 4));
  // Beside the line, on the side with room.
  const int x = static_cast<int>(plot_->xAxis->coordToPixel(t));
  const int left =
      x + 8 + cursor_label_->width() < r.right() ? x + 8 : x - 8 - cursor_label_->width();
  cursor_label_->move(std::clamp(left, r.left() + 2, r.right() - 1 - cursor_label_->width()),
                      r.top() + 2);
  cursor_label_->show();
  cursor_label_->raise();
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

QString LivePlot::cursorText() const {
  return cursor_label_->isHidden() ? QString() : cursor_text_;
}

void LivePlot::setChannelVisible(int channel, bool visible) {
  QCPGraph* graph = plot_->graph(channel);
  graph->setVisible(visible);
  // A hidden channel's entry stays, struck through and dimmed: the operator sees it is off
  // and where to click to have it back.
  if (QCPPlottableLegendItem* entry = plot_->legend->itemWithPlottable(graph)) {
    QFont f = entry->font();
    f.setStrikeOut(!visible);
    entry->setFont(f);
    entry->setTextColor(visible ? kPlotForeground : kPlotForeground.darker(220));
  }
  full_replot_ = true;
  drawn_revision_ = ~std::uint64_t{0};
  if (!paused_) return endBatch();
  drawPaused();
}

bool LivePlot::channelVisible(int channel) const {
  return plot_->graph(channel)->visible();
}

void LivePlot::setChannelWidth(int channel, double width) {
  QPen pen = plot_->graph(channel)->pen();
  if (pen.widthF() == width) return;
  pen.setWidthF(width);
  plot_->graph(channel)->setPen(pen);
  full_replot_ = true;  // the legend shows the pen
}

void LivePlot::clear() {
  earliest_ = -1.0;
  for (ColumnEnvelope& e : envelopes_) e.clear();
  for (int i = 0; i < plot_->graphCount(); ++i) plot_->graph(i)->data()->clear();
}

QString LivePlot::channelName(int channel) const {
  return plot_->graph(channel)->name();
}

int LivePlot::pointCount(int channel) const {
  return plot_->graph(channel)->dataCount();
}

void LivePlot::replotNow() {
  redraw();
  plot_->replot(QCustomPlot::rpImmediateRefresh);
}

bool LivePlot::exportImage(const QString& file) {
  redraw();  // also when hidden or paused: the file shows what the columns hold
  if (file.endsWith(".pdf", Qt::CaseInsensitive)) return plot_->savePdf(file);
  if (!file.endsWith(".svg", Qt::CaseInsensitive)) return plot_->savePng(file);
  // QCustomPlot has no SVG writer; it draws onto any painter, and QSvgGenerator is one.
  QSvgGenerator svg;
  svg.setFileName(file);
  svg.setSize(plot_->size());
  svg.setViewBox(QRect(QPoint(0, 0), plot_->size()));
  svg.setTitle(plot_->yAxis->label());
  QCPPainter painter;
  if (!painter.begin(&svg)) return false;
  plot_->toPainter(&painter, plot_->width(), plot_->height());
  return painter.end();
}

}  // namespace nacelle::ui
