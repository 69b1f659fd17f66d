// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/comparison_figure.hpp"

#include <QPainter>
#include <QPixmap>
#include <algorithm>

#include <qcustomplot.h>
#include "plots/plot_style.hpp"
#include "plots/strategy_style.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::ui {
namespace {

// Two lines of the caption: on one, it ran past the figure's right edge ("min-inf 101.3").
constexpr int kCaptionHeight = 44;
constexpr int kCaptionMargin = 10, kCaptionRightMargin = 20;
constexpr double kLeadIn = ComparisonRecording::kLeadIn, kTrail = ComparisonRecording::kTrail;

/// Forces (row 0) and null-space projections (row 1) of every strategy in run k's column.
void addRunColumn(QCustomPlot& plot, const ComparisonRecording::Run& r, int k, double duration,
                  const QCPRange range[2]) {
  for (int row = 0; row < 2; ++row) {
    auto* rect = new QCPAxisRect(&plot);
    plot.plotLayout()->addElement(1 + row, k, rect);
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    QCPAxis* y = rect->axis(QCPAxis::atLeft);
    for (QCPAxis* axis : {x, y}) styleAxis(axis);
    x->setRange(-kLeadIn, duration + kTrail);
    const double pad = 0.06 * range[row].size();
    y->setRange(range[row].lower - pad, range[row].upper + pad);
    if (k == 0) y->setLabel(row == 0 ? "drive forces (N)" : "null-space projection (N)");
    if (row == 1) x->setLabel("s from the start of the measured move");
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        QCPGraph* graph = plot.addGraph(x, y);
        QPen pen(kStrategyColour[j].darker(100 + 25 * i));
        pen.setWidthF(j == k ? 2.5 : 1.0);
        graph->setPen(pen);
        QVector<double> keys, values;
        keys.reserve(static_cast<qsizetype>(r.samples.size()));
        values.reserve(static_cast<qsizetype>(r.samples.size()));
        for (const ComparisonRecording::Sample& f : r.samples) {
          keys.append(f.time - r.begin);
          values.append(row == 0 ? f.force[j][i] : f.null[j][i]);
        }
        graph->setData(keys, values, true);
      }
  }
}

}  // namespace

QImage drawComparisonFigure(const ComparisonRecording& recording,
                            const telemetry::ComparisonReport& s, const QString& move,
                            const QFont& font) {
  const double* paper = trajectory::kArchiPaperPeakForce;
  double duration = 0.0;
  QCPRange range[2] = {QCPRange(-1.0, 1.0), QCPRange(-1.0, 1.0)};
  for (int k = 0; k < 3; ++k) {
    const ComparisonRecording::Run& r = recording.run(k);
    if (r.begin >= 0.0) duration = std::max(duration, r.end - r.begin);
    for (const ComparisonRecording::Sample& f : r.samples)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          range[0].expand(f.force[j][i]);
          range[1].expand(f.null[j][i]);
        }
  }
  QCustomPlot plot;  // offscreen, once per comparison
  plot.setBackground(kPlotBackground);
  plot.plotLayout()->clear();
  for (int k = 0; k < 3; ++k) {
    const ComparisonRecording::Run& r = recording.run(k);
    const QString detail =
        r.samples.empty() ? QString("no telemetry of this run")
                          : QString("peak |F| %1 N (paper %2 N)%3")
                                .arg(s.runs[k].peak_force, 0, 'f', 1)
                                .arg(paper[k], 0, 'f', 0)
                                .arg(r.truncated ? QString(", cut: too long to keep") : QString());
    // On two lines: on one, run 3's ran past the figure's right edge.
    auto* title = new QCPTextElement(
        &plot, QString("run %1: %2 applied\n%3").arg(k + 1).arg(strategyText(k), detail),
        QFont(font.family(), 10, QFont::Bold));
    title->setTextColor(kStrategyColour[k]);
    plot.plotLayout()->addElement(0, k, title);
    addRunColumn(plot, r, k, duration, range);
  }
  plot.plotLayout()->setRowStretchFactors({0.01, 3.0, 2.0});
  const QPixmap picture =
      plot.toPixmap(kComparisonFigureWidth, kComparisonFigureHeight - kCaptionHeight);

  QImage figure(kComparisonFigureWidth, kComparisonFigureHeight, QImage::Format_RGB32);
  figure.fill(kPlotBackground);
  QPainter painter(&figure);
  painter.setPen(kPlotForeground);
  painter.setFont(QFont(font.family(), 10));
  const QString caption =
      QString(
          "Compared on nacelle-rt, %1: all three strategies computed on the same state "
          "every cycle, the applied one thick; F1 to F4 from light to dark. Measured "
          "peaks: two-arm %2 N, min-2 %3 N, min-inf %4 N.")
          .arg(move)
          .arg(s.runs[0].peak_force, 0, 'f', 1)
          .arg(s.runs[1].peak_force, 0, 'f', 1)
          .arg(s.runs[2].peak_force, 0, 'f', 1);
  painter.drawText(
      QRect(kCaptionMargin, 0, kComparisonFigureWidth - kCaptionMargin - kCaptionRightMargin,
            kCaptionHeight),
      Qt::AlignLeft | Qt::AlignVCenter | Qt::TextWordWrap, caption);
  painter.drawPixmap(0, kCaptionHeight, picture);
  painter.end();
  return figure;
}

}  // namespace nacelle::ui
