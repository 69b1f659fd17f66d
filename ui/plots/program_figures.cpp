// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/program_figures.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <qcustomplot.h>

#include "plots/strategy_style.hpp"

namespace nacelle::ui {
namespace {

/// Both programs' figures: one size, so that an ARCHI and a DexTAR report sit side by side.
constexpr int kWidth = 1000, kHeight = 440;

void addTitle(QCustomPlot& plot, const std::string& title) {
  plot.resize(kWidth, kHeight);
  plot.plotLayout()->insertRow(0);
  plot.plotLayout()->addElement(
      0, 0,
      new QCPTextElement(&plot, QString::fromStdString(title), QFont("sans", 11, QFont::Bold)));
}

void addCurve(QCustomPlot& plot, const QString& name, const QColor& colour, double width,
              const QVector<double>& time, const QVector<double>& values) {
  QCPGraph* g = plot.addGraph();
  g->setName(name);
  QPen pen(colour);
  pen.setWidthF(width);
  g->setPen(pen);
  g->setData(time, values, true);
}

/// N curves over time, taken from a run's or a preview's samples by `value(sample, k)`.
template <std::size_t N>
struct Curves {
  QVector<double> time;
  std::array<QVector<double>, N> values;
};
template <std::size_t N, class Samples, class Value>
Curves<N> curvesOf(const Samples& samples, Value value) {
  Curves<N> c;
  for (const auto& s : samples) {
    c.time.push_back(s.time);
    for (std::size_t k = 0; k < N; ++k) c.values[k].push_back(value(s, k));
  }
  return c;
}

/// A dotted line down the plot where a step starts, and `text` at (`label_time`, `label_y`).
QCPItemText* addStepMark(QCustomPlot& plot, double start, double label_time, double label_y,
                         const QString& text) {
  auto* line = new QCPItemStraightLine(&plot);
  line->point1->setCoords(start, 0.0);
  line->point2->setCoords(start, 1.0);
  line->setPen(QPen(QColor(150, 150, 150), 1, Qt::DotLine));
  auto* label = new QCPItemText(&plot);
  label->position->setCoords(label_time, label_y);
  label->setText(text);
  label->setFont(QFont("sans", 8));
  label->setColor(QColor(90, 90, 90));
  return label;
}

/// The legend in a row of its own under the plot (inside, it hid the first step's curves),
/// then the PNG.
void legendBelowAndSave(QCustomPlot& plot, const std::filesystem::path& file) {
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont("sans", 9));
  plot.axisRect()->insetLayout()->take(plot.legend);
  plot.plotLayout()->addElement(2, 0, plot.legend);
  plot.legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot.legend->setBorderPen(Qt::NoPen);
  plot.plotLayout()->setRowStretchFactor(2, 0.001);
  if (!plot.savePng(QString::fromStdString(file.string()), kWidth, kHeight))
    throw std::runtime_error(file.string() + ": cannot write the PNG");
}

}  // namespace

void writeProgramPreviewFigure(const std::filesystem::path& file, const std::string& title,
                               const program::ProgramPreview& preview) {
  const std::array<QColor, 3> colours = {QColor(230, 120, 20), QColor(31, 119, 180),
                                         QColor(44, 160, 44)};
  const Curves<3> c =
      curvesOf<3>(preview.samples, [](const program::PreviewSample& s, std::size_t k) {
        return s.forces[k].cwiseAbs().maxCoeff();  // the largest drive force, by strategy
      });
  const QVector<double>& time = c.time;
  const std::array<QVector<double>, 3>& peak = c.values;
  QCustomPlot plot;
  addTitle(plot, title);
  for (std::size_t k = 0; k < 3; ++k) {
    const program::StrategyLoad& total = preview.total[k];
    addCurve(plot,
             QString("%1: peak %2 N (drive %3), RMS %4 N")
                 .arg(strategyText(static_cast<int>(k)))
                 .arg(total.peak_force, 0, 'f', 1)
                 .arg(total.peak_drive + 1)
                 .arg(total.rms_force, 0, 'f', 1),
             colours[k], 1.6, time, peak[k]);
  }
  const double end = std::max(preview.duration, 0.1);
  QCPGraph* limit = plot.addGraph();
  limit->setName(QString("limit %1 N").arg(preview.force_limit, 0, 'f', 0));
  limit->setPen(QPen(QColor(214, 39, 40), 1.5, Qt::DashLine));
  limit->setData({0.0, end}, {preview.force_limit, preview.force_limit});
  // The steps: a dotted line at each move's start, its number above.
  double top = 0.0;
  for (const auto& series : peak)
    for (const double v : series) top = std::max(top, v);
  // To scale with the limit when the program comes near it; otherwise zoomed on the forces
  // (the legend still names the limit and the margin is in the JSON).
  const bool near_limit = top > 0.5 * preview.force_limit;
  const double y_top = 1.12 * (near_limit ? std::max(top, preview.force_limit) : top);
  if (!near_limit) {
    limit->setVisible(false);
    limit->removeFromLegend();
  }
  for (const program::StepPreview& s : preview.steps) {
    if (s.kind != program::StepKind::kMove) continue;
    addStepMark(plot, s.start, s.start + 0.5 * s.duration, 0.97 * y_top, QString::number(s.step));
  }
  plot.xAxis->setLabel("program time (s)");
  plot.yAxis->setLabel(near_limit ? "largest drive force (N)"
                                  : QString("largest drive force (N; the %1 N limit is off scale)")
                                        .arg(preview.force_limit, 0, 'f', 0));
  plot.xAxis->setRange(0.0, end);
  plot.yAxis->setRange(0.0, std::max(y_top, 1.0));
  legendBelowAndSave(plot, file);
}

void writeDextarProgramFigure(const std::filesystem::path& file, const std::string& title,
                              const experiment::DextarProgramRun& run,
                              const program::DextarProgramPreview& preview) {
  const std::array<QColor, 2> colours = {QColor(31, 119, 180), QColor(214, 39, 40)};
  const Curves<2> c =
      curvesOf<2>(run.samples, [](const experiment::DextarProgramSample& s, std::size_t i) {
        return s.torque[static_cast<int>(i)];
      });
  const QVector<double>& time = c.time;
  const std::array<QVector<double>, 2>& torque = c.values;
  QCustomPlot plot;
  addTitle(plot, title);
  for (std::size_t i = 0; i < 2; ++i)
    addCurve(plot, QString("motor %1: torque asked").arg(i + 1), colours[i], 1.4, time, torque[i]);
  const double end = time.isEmpty() ? 0.1 : std::max(time.back(), 0.1);
  const double limit = preview.torque_limit;
  for (const double sign : {1.0, -1.0}) {
    QCPGraph* g = plot.addGraph();
    g->setName(QString("limit ±%1 N·m (applied torque is clamped there)").arg(limit, 0, 'f', 0));
    g->setPen(QPen(QColor(120, 120, 120), 1.2, Qt::DashLine));
    g->setData({0.0, end}, {sign * limit, sign * limit});
    if (sign < 0) g->removeFromLegend();
  }
  double top = limit;
  for (const auto& series : torque)
    for (const double v : series) top = std::max(top, std::abs(v));
  const double y_top = 1.15 * top;
  // The steps as they ran: the program time each step's first cycle had.
  int last_step = 0, last_pass = 0;
  for (const experiment::DextarProgramSample& s : run.samples) {
    if (s.step == last_step && s.pass == last_pass) continue;
    last_step = s.step;
    last_pass = s.pass;
    QString text = QString::number(s.step);
    for (const program::DextarStepPreview& sp : preview.steps)
      if (sp.step == s.step && sp.kind != program::StepKind::kDwell)
        text += QString(" (%1 predicted)").arg(sp.peak_torque, 0, 'f', 1);
    addStepMark(plot, s.time, s.time + 0.01, 0.97 * y_top, text)
        ->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop);
  }
  plot.xAxis->setLabel("program time (s)");
  plot.yAxis->setLabel("motor torque (N·m)");
  plot.xAxis->setRange(0.0, end);
  plot.yAxis->setRange(-y_top, y_top);
  legendBelowAndSave(plot, file);
}

}  // namespace nacelle::ui
