#include "plots/live_plot.hpp"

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
  setMinimumHeight(140);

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
  plot_->xAxis->setLabel("time (s)");
  plot_->yAxis->setLabel(title + " (" + unit + ")");
  plot_->legend->setVisible(true);
  plot_->legend->setBrush(QColor(30, 32, 36, 200));
  plot_->legend->setTextColor(foreground);
  plot_->legend->setBorderPen(QPen(grid));
  plot_->legend->setFont(QFont(font().family(), 8));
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
  for (const Channel& c : channels) {
    QCPGraph* graph = plot_->addGraph();
    graph->setName(c.name);
    QPen pen(c.colour);
    pen.setCosmetic(true);
    graph->setPen(pen);
    graph->setAdaptiveSampling(true);
  }
}

void LivePlot::append(double time, const double* values) {
  if (earliest_ < 0.0 || time < earliest_) earliest_ = time;
  latest_ = time;
  for (int i = 0; i < plot_->graphCount(); ++i) plot_->graph(i)->addData(time, values[i]);
}

void LivePlot::appendGap(double time) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < plot_->graphCount(); ++i) plot_->graph(i)->addData(time, nan);
}

void LivePlot::endBatch() {
  const double start = latest_ - window_;
  for (int i = 0; i < plot_->graphCount(); ++i) plot_->graph(i)->data()->removeBefore(start);
  if (paused_) return;
  // Until a whole window has come, show what there is rather than an empty past.
  plot_->xAxis->setRange(std::max(start, earliest_), std::max(latest_, earliest_ + 1e-3));
  bool found = false;
  const QCPRange y = plot_->graph(0)->data()->valueRange(found);
  QCPRange all = found ? y : QCPRange(-1, 1);
  for (int i = 1; i < plot_->graphCount(); ++i) {
    if (!plot_->graph(i)->visible()) continue;
    bool ok = false;
    const QCPRange r = plot_->graph(i)->data()->valueRange(ok);
    if (ok) all.expand(r);
  }
  const double pad = std::max(1e-9, 0.08 * all.size());
  plot_->yAxis->setRange(all.lower - pad, all.upper + pad);
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void LivePlot::setChannelVisible(int channel, bool visible) {
  plot_->graph(channel)->setVisible(visible);
}

void LivePlot::setChannelWidth(int channel, double width) {
  QPen pen = plot_->graph(channel)->pen();
  if (pen.widthF() == width) return;
  pen.setWidthF(width);
  plot_->graph(channel)->setPen(pen);
}

void LivePlot::clear() {
  earliest_ = -1.0;
  for (int i = 0; i < plot_->graphCount(); ++i) plot_->graph(i)->data()->clear();
}

int LivePlot::pointCount(int channel) const {
  return plot_->graph(channel)->dataCount();
}

void LivePlot::replotNow() {
  plot_->replot(QCustomPlot::rpImmediateRefresh);
}

bool LivePlot::exportImage(const QString& file) {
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
