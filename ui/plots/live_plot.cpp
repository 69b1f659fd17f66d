#include "plots/live_plot.hpp"

#include <QLabel>
#include <QSvgGenerator>
#include <QVBoxLayout>
#include <limits>

#include <qcustomplot.h>

namespace nacelle::ui {

LivePlot::LivePlot(const QString& title, const QString& unit, const std::vector<Channel>& channels,
                   QWidget* parent)
    : QWidget(parent), plot_(new QCustomPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);
  setMinimumHeight(100);  // five of them fit a 768-pixel screen

  const QColor background(30, 32, 36), foreground(200, 204, 210), grid(60, 64, 70);
  plot_->setBackground(background);
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis}) {
    axis->setBasePen(QPen(foreground));
    axis->setTickPen(QPen(foreground));
    axis->setSubTickPen(QPen(foreground));
    axis->setTickLabelColor(foreground);
    axis->setLabelColor(foreground);
    axis->grid()->setPen(QPen(grid, 1, Qt::DotLine));
  }
  plot_->xAxis->setLabel("time (s, 0 = now)");
  plot_->yAxis->setLabel(title + " (" + unit + ")");
  plot_->legend->setVisible(true);
  plot_->legend->setBrush(QColor(30, 32, 36, 200));
  plot_->legend->setTextColor(foreground);
  plot_->legend->setBorderPen(QPen(grid));
  plot_->legend->setFont(QFont(font().family(), 8));
  // One row at the top left, over the oldest samples: the newest, at the right, stay in view,
  // and a plot 100 px high keeps room for its curves.
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignLeft | Qt::AlignTop);
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->legend->setWrap(0);
  plot_->legend->setRowSpacing(0);
  plot_->legend->setColumnSpacing(4);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->axisRect()->setRangeZoom(Qt::Vertical);
  plot_->axisRect()->setRangeDrag(Qt::Vertical);
  // Thousands of points a tick: no antialiasing, cosmetic pens.
  plot_->setNotAntialiasedElements(QCP::aeAll);
  // Clicking a legend entry shows or hides its channel.
  plot_->setInteractions(plot_->interactions() | QCP::iSelectLegend);
  connect(plot_, &QCustomPlot::legendClick, this,
          [this](QCPLegend*, QCPAbstractLegendItem* item, QMouseEvent*) {
            auto* entry = qobject_cast<QCPPlottableLegendItem*>(item);
            if (entry == nullptr) return;
            QCPAbstractPlottable* graph = entry->plottable();
            graph->setVisible(!graph->visible());
            entry->setTextColor(graph->visible() ? QColor(200, 204, 210) : QColor(100, 104, 110));
            plot_->replot(QCustomPlot::rpQueuedReplot);
          });
  // The graphs on a buffered layer of their own: with the x axis fixed at "seconds ago" and the
  // y range changed only when the data leave it, most frames repaint that layer alone, not the
  // axes, ticks, labels and legend.
  plot_->addLayer("graphs", plot_->layer("main"), QCustomPlot::limAbove);
  graph_layer_ = plot_->layer("graphs");
  graph_layer_->setMode(QCPLayer::lmBuffered);
  plot_->xAxis->setRange(-window_, 0.0);
  // Paused, every zoom or pan in time redraws the columns it shows, at its own resolution.
  connect(plot_->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
          [this](const QCPRange&) {
            if (paused_ && !drawing_paused_) {
              drawing_paused_ = true;
              drawPaused();
              drawing_paused_ = false;
            }
          });
  badge_ = new QLabel("PAUSED · wheel and drag to zoom and pan · P resumes", plot_);
  badge_->setStyleSheet(
      "QLabel { background: rgba(255, 167, 38, 200); color: black; font-weight: bold;"
      " padding: 2px 6px; border-radius: 3px; }");
  badge_->move(60, 4);
  badge_->adjustSize();
  badge_->hide();
  for (const Channel& c : channels) {
    QCPGraph* graph = plot_->addGraph();
    graph->setLayer(graph_layer_);
    graph->setName(c.name);
    QPen pen(c.colour);
    pen.setCosmetic(true);
    graph->setPen(pen);
    graph->setAdaptiveSampling(true);
    envelopes_.emplace_back(window_ / kColumns);
  }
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
  drawn_revision_ = revision;
  redraw();
}

QCPRange LivePlot::buildGraphs(double origin, double from, double to, bool& found) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QCPRange all;
  found = false;
  QVector<QCPGraphData> points;
  // The model keeps kColumns per window; the plot draws one group of them per pixel column.
  const int pixels = std::max(50, plot_->axisRect()->width());
  const double span = std::max(to - from, 1e-6);
  const int columns_shown = static_cast<int>(std::ceil(span / (window_ / kColumns)));
  const int group = std::max(1, (columns_shown + pixels - 1) / pixels);
  for (int i = 0; i < plot_->graphCount(); ++i) {
    const ColumnEnvelope& e = envelopes_[static_cast<std::size_t>(i)];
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
        if (!found) all = QCPRange(c.min, c.max);
        all.expand(QCPRange(c.min, c.max));
        found = true;
      }
    }
    plot_->graph(i)->data()->set(points, true);
  }
  return all;
}

void LivePlot::redraw() {
  ++redraws_;
  if (paused_) return drawPaused();
  const double start = latest_ - window_;
  const double span = std::min(window_, std::max(latest_ - std::max(start, earliest_), 1e-3));
  bool found = false;
  QCPRange all = buildGraphs(latest_, latest_ - span, latest_, found);
  // Until a whole window has come, show what there is rather than an empty past.
  if (plot_->xAxis->range().lower != -span) {
    plot_->xAxis->setRange(-span, 0.0);
    full_replot_ = true;
  }
  if (!found) all = QCPRange(-1, 1);
  // The y range follows the data at once when they leave it, and shrinks only when they use
  // less than half of it: a steady range lets a frame repaint the graphs alone.
  const QCPRange shown = plot_->yAxis->range();
  const double pad = std::max(1e-9, 0.08 * all.size());
  const bool outside = all.lower < shown.lower || all.upper > shown.upper;
  const bool loose = all.size() + 2 * pad < 0.5 * shown.size();
  if (outside || loose || full_replot_) {
    plot_->yAxis->setRange(all.lower - pad, all.upper + pad);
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
    drawPaused();
  } else {
    plot_->axisRect()->setRangeZoom(Qt::Vertical);
    plot_->axisRect()->setRangeDrag(Qt::Vertical);
    badge_->hide();
    full_replot_ = true;
    drawn_revision_ = ~std::uint64_t{0};
    redraw();
  }
}

void LivePlot::drawPaused() {
  // Times relative to the pause; the x range is the operator's.
  const QCPRange x = plot_->xAxis->range();
  bool found = false;
  buildGraphs(paused_latest_, paused_latest_ + x.lower, paused_latest_ + x.upper, found);
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void LivePlot::setChannelVisible(int channel, bool visible) {
  plot_->graph(channel)->setVisible(visible);
  full_replot_ = true;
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
