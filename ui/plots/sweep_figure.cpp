// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/sweep_figure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <qcustomplot.h>

#include "plots/figure_file.hpp"

namespace nacelle::ui {
namespace {

constexpr int kPanelWidth = 520, kPanelHeight = 420, kPanelsPerRow = 3;

/// Colour-blind-safe (Okabe–Ito), in the series' order.
QColor seriesColour(std::size_t i) {
  static const QColor colours[] = {QColor(0, 114, 178), QColor(213, 94, 0),
                                   QColor(0, 158, 115), QColor(204, 121, 167),
                                   QColor(230, 159, 0), QColor(86, 180, 233)};
  return colours[i % std::size(colours)];
}

}  // namespace

void writeSweepFigure(const std::filesystem::path& file, const SweepFigure& figure) {
  if (figure.parameters.empty() || figure.cells.empty())
    throw std::runtime_error("a sweep figure needs swept parameters and cells that ran");
  const int panels = static_cast<int>(figure.parameters.size());
  // Four parameters two by two, not three and one.
  const int per_row = panels == 4 ? 2 : kPanelsPerRow;
  const int columns = std::min(panels, per_row);
  const int rows = (panels + per_row - 1) / per_row;
  // At least the title's width: one parameter is one panel.
  const int width = std::max(columns * kPanelWidth, 900), height = rows * kPanelHeight + 110;

  QCustomPlot plot;
  plot.resize(width, height);
  plot.setAutoAddPlottableToLegend(false);  // only the series' entries, added below
  plot.plotLayout()->clear();
  plot.plotLayout()->addElement(0, 0,
                                new QCPTextElement(&plot, QString::fromStdString(figure.title),
                                                   QFont("sans", 12, QFont::Bold)));
  plot.plotLayout()->addElement(
      1, 0, new QCPTextElement(&plot, QString::fromStdString(figure.subtitle), QFont("sans", 9)));
  auto* grid = new QCPLayoutGrid;
  plot.plotLayout()->addElement(2, 0, grid);
  // The legend a row of its own under the panels, in the layout before any item joins it (an
  // item needs the legend's plot).
  auto* legend = new QCPLegend;
  plot.plotLayout()->addElement(3, 0, legend);
  legend->setLayer("legend");
  legend->setFont(QFont("sans", 9));
  legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  legend->setWrap(6);

  double low = INFINITY, high = -INFINITY;
  for (const SweepFigure::Cell& c : figure.cells) {
    low = std::min(low, c.y);
    high = std::max(high, c.y);
  }
  const double pad = std::max(0.05 * (high - low), 1e-3 * std::max(1.0, std::abs(high)));
  for (int p = 0; p < panels; ++p) {
    auto* rect = new QCPAxisRect(&plot);
    grid->addElement(p / per_row, p % per_row, rect);
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    QCPAxis* y = rect->axis(QCPAxis::atLeft);
    x->setLabel(QString::fromStdString(figure.parameters[static_cast<std::size_t>(p)]));
    y->setLabel(QString::fromStdString(figure.y_label));
    const bool log =
        static_cast<std::size_t>(p) < figure.log.size() && figure.log[static_cast<std::size_t>(p)];
    if (log) {
      x->setScaleType(QCPAxis::stLogarithmic);
      x->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    }
    double x_low = INFINITY, x_high = -INFINITY;
    for (std::size_t s = 0; s < figure.series.size(); ++s) {
      for (const bool filled : {true, false}) {
        auto* marks = new QCPGraph(x, y);
        marks->setLineStyle(QCPGraph::lsNone);
        const QColor colour = seriesColour(s);
        marks->setScatterStyle(
            filled ? QCPScatterStyle(QCPScatterStyle::ssDisc, colour, colour, 6)
                   : QCPScatterStyle(QCPScatterStyle::ssCircle, QPen(colour, 1.5), Qt::NoBrush, 7));
        bool any = false;
        for (const SweepFigure::Cell& c : figure.cells) {
          if (c.series != s || c.filled != filled) continue;
          const double v = c.x[static_cast<std::size_t>(p)];
          marks->addData(v, c.y);
          x_low = std::min(x_low, v);
          x_high = std::max(x_high, v);
          any = true;
        }
        // One legend entry a series (and one for the hollow marks' meaning), from the first
        // panel's graphs.
        if (p == 0 && any && (filled || figure.hollow_means.empty())) {
          marks->setName(QString::fromStdString(figure.series[s]));
          legend->addItem(new QCPPlottableLegendItem(legend, marks));
        } else if (p == 0 && any && !filled) {
          marks->setName(QString::fromStdString(figure.series[s] + ", " + figure.hollow_means));
          legend->addItem(new QCPPlottableLegendItem(legend, marks));
        }
      }
    }
    if (std::isfinite(x_low)) {
      if (log) {
        x->setRange(x_low / 1.05, x_high * 1.05);
      } else {
        const double x_pad =
            std::max(0.04 * (x_high - x_low), 1e-9 * std::max(1.0, std::abs(x_high)));
        x->setRange(x_low - x_pad, x_high + x_pad);
      }
    }
    y->setRange(low - pad, high + pad);
  }
  plot.plotLayout()->setRowStretchFactor(3, 0.001);
  plot.plotLayout()->setRowStretchFactor(0, 0.001);
  plot.plotLayout()->setRowStretchFactor(1, 0.001);
  writeFigure(plot, file, width, height);
}

}  // namespace nacelle::ui
