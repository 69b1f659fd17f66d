// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/archi_preview_pane.hpp"

#include <QStringList>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <qcustomplot.h>

#include "connection/rt_connection.hpp"
#include "plots/plot_style.hpp"
#include "plots/strategy_style.hpp"

namespace nacelle::ui {

using program::StepKind;

ArchiPreviewPane::ArchiPreviewPane(const archi::ArchiModel& model, QWidget* parent)
    : dynamics_(model), plot_(new QCustomPlot(parent)) {
  plot_->setMinimumHeight(130);
  plot_->setBackground(kPlotBackground);
  const QColor foreground = kPlotForeground;
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis}) styleAxis(axis);
  plot_->xAxis->setLabel("program time (s)");
  plot_->yAxis->setLabel("N");
  plot_->legend->setVisible(true);
  plot_->legend->setBrush(QColor(30, 32, 36, 200));
  plot_->legend->setTextColor(foreground);
  plot_->legend->setFont(QFont(parent->font().family(), 8));
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->legend->setWrap(0);
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignLeft | Qt::AlignTop);
  for (int k = 0; k < 3; ++k) {
    QCPGraph* g = plot_->addGraph();
    g->setName(QString("%1 max |F|").arg(strategyText(k)));
    g->setPen(QPen(kStrategyColour[k], 1.5));
  }
  QCPGraph* limit = plot_->addGraph();
  limit->setName("limit");
  limit->setPen(QPen(QColor(239, 83, 80), 1.5, Qt::DashLine));
  plot_->setToolTip("Predicted largest drive force of each strategy along the program");
}

ProgramTerms ArchiPreviewPane::terms() const {
  ProgramTerms t;
  t.robot = "archi";
  t.command_channels = {"F1", "F2", "F3", "F4"};
  return t;
}

QWidget* ArchiPreviewPane::widget() {
  return plot_;
}

ProgramCheck ArchiPreviewPane::check(const program::Program& program, const RtConnection& rt) {
  const link::Status& s = rt.status();
  program::PreviewOptions options;
  options.keep_samples = true;
  // What nacelle-rt runs; before it says, no preload and min-2 (the shipped configuration's).
  const double preload = rt.setting("preload"), strategy = rt.setting("strategy");
  options.preload = std::isfinite(preload) ? preload : 0.0;
  options.initial_strategy = strategy >= 0.0 && strategy <= 2.0
                                 ? static_cast<distribution::Strategy>(strategy)
                                 : distribution::Strategy::kMinEuclideanNorm;
  ProgramCheck c;
  c.from = archi::Pose(s.pose[0], s.pose[1], s.pose[2]);
  c.preview = program.steps.empty()
                  ? program::ProgramPreview{}
                  : program::previewArchiProgram(program, dynamics_, c.from, options);
  const program::ProgramPreview& preview = c.preview;
  // Predicted peaks beside each move, the largest over the passes: with repeat, pass 2's
  // first move starts from where the last one ended and may ask more than pass 1's (which
  // could be no motion at all), and the measured peak beside it is over every pass too.
  c.predicted.assign(program.steps.size(), QString());
  std::vector<std::array<double, 3>> peaks(program.steps.size(), {-1.0, -1.0, -1.0});
  for (const program::StepPreview& sp : preview.steps) {
    if (sp.kind != StepKind::kMove) continue;
    auto& peak = peaks[static_cast<std::size_t>(sp.step - 1)];
    for (std::size_t k = 0; k < 3; ++k) peak[k] = std::max(peak[k], sp.load[k].peak_force);
  }
  for (std::size_t row = 0; row < peaks.size(); ++row)
    if (peaks[row][0] >= 0.0)
      c.predicted[row] = QString("%1 / %2 / %3")
                             .arg(peaks[row][0], 0, 'f', 0)
                             .arg(peaks[row][1], 0, 'f', 0)
                             .arg(peaks[row][2], 0, 'f', 0);
  plot(preview);
  // The answer the operator asks.
  if (program.steps.empty()) {
    c.verdict = "no steps: teach a move, or open a program";
  } else if (!preview.ok) {
    c.verdict = QString("refused: %1").arg(QString::fromStdString(preview.problem));
    c.tone = MessageLine::Tone::kWarning;
  } else {
    QStringList within;
    for (const distribution::Strategy st : preview.within_limit)
      within << QString::fromLatin1(distribution::strategyName(st).data());
    c.verdict = QString(
                    "%1 s · under %2 N throughout: %3 · peaks two-arm %4, min-2 %5, "
                    "min-inf %6 N")
                    .arg(preview.duration, 0, 'f', 1)
                    .arg(preview.force_limit, 0, 'f', 0)
                    .arg(within.isEmpty() ? QString("none") : within.join(", "))
                    .arg(preview.total[0].peak_force, 0, 'f', 0)
                    .arg(preview.total[1].peak_force, 0, 'f', 0)
                    .arg(preview.total[2].peak_force, 0, 'f', 0);
    c.tone = MessageLine::Tone::kPlain;
  }
  return c;
}

void ArchiPreviewPane::plot(const program::ProgramPreview& preview) {
  // Each strategy's largest drive force over program time.
  QVector<double> t, f[3];
  for (const program::PreviewSample& ps : preview.samples) {
    t.append(ps.time);
    for (int k = 0; k < 3; ++k)
      f[k].append(ps.forces[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff());
  }
  for (int k = 0; k < 3; ++k) plot_->graph(k)->setData(t, f[k], true);
  const double end = std::max(preview.duration, 0.1);
  plot_->graph(3)->setData({0.0, end}, {preview.force_limit, preview.force_limit});
  plot_->xAxis->setRange(0.0, end);
  double top = preview.force_limit;
  for (int k = 0; k < 3; ++k)
    top = std::max(top, preview.total[static_cast<std::size_t>(k)].peak_force);
  plot_->yAxis->setRange(0.0, 1.08 * std::max(top, 1.0));
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

}  // namespace nacelle::ui
