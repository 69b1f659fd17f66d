// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/crossing_figures.hpp"

#include <algorithm>
#include <stdexcept>

#include <qcustomplot.h>

#include "plots/figure_file.hpp"

#include "units/angles.hpp"

namespace nacelle::ui {
namespace {

constexpr int kWidth = 900;
constexpr int kHeight = 420;
const QColor kMotorColours[2] = {QColor(31, 119, 180), QColor(214, 39, 40)};

struct Series {
  QString name;
  QVector<double> values;
  QColor colour;
  Qt::PenStyle style = Qt::SolidLine;
};

QCPTextElement* addTitle(QCustomPlot& plot, const QString& title) {
  plot.plotLayout()->insertRow(0);
  auto* heading = new QCPTextElement(&plot, title, QFont("sans", 11, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, heading);
  return heading;
}

void save(QCustomPlot& plot, const std::filesystem::path& file, int width, int height) {
  writeFigure(plot, file, width, height);  // and its SVG beside it
}

std::filesystem::path plotSeries(const std::filesystem::path& file, const QString& title,
                                 const QString& y_label, const QVector<double>& time,
                                 const std::vector<Series>& series,
                                 const std::vector<double>& crossings) {
  QCustomPlot plot;
  plot.resize(kWidth, kHeight);
  addTitle(plot, title);
  for (const Series& s : series) {
    QCPGraph* graph = plot.addGraph();
    graph->setName(s.name);
    QPen pen(s.colour);
    pen.setWidthF(1.5);
    pen.setStyle(s.style);
    graph->setPen(pen);
    graph->setData(time, s.values, true);
    if (s.name.isEmpty()) graph->removeFromLegend();
  }
  plot.xAxis->setLabel("time (s)");
  plot.yAxis->setLabel(y_label);
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont("sans", 9));
  plot.rescaleAxes();
  const QCPRange y = plot.yAxis->range();
  const double pad = 0.06 * std::max(y.size(), 1e-9);
  plot.yAxis->setRange(y.lower - pad, y.upper + pad);
  // The planned crossings, so a lag behind them is visible.
  for (double t : crossings) {
    auto* line = new QCPItemStraightLine(&plot);
    line->point1->setCoords(t, 0.0);
    line->point2->setCoords(t, 1.0);
    line->setPen(QPen(QColor(120, 120, 120), 1.0, Qt::DotLine));
  }
  plot.xAxis->grid()->setSubGridVisible(true);
  save(plot, file, kWidth, kHeight);
  return file;
}

}  // namespace

std::vector<std::filesystem::path> writeCrossingFigures(const std::filesystem::path& dir,
                                                        const std::string& prefix,
                                                        const experiment::CrossingRun& run,
                                                        double torque_limit) {
  QVector<double> time, limit_high, limit_low, delta, sigma, y_desired, y_actual;
  QVector<double> torque[2], error[2], tension[2], line_true, line_estimate;
  for (const experiment::CrossingSample& s : run.samples) {
    time.push_back(s.time);
    for (int i = 0; i < 2; ++i) {
      torque[i].push_back(s.applied[i]);
      error[i].push_back(units::degrees(s.error[i]));
    }
    limit_high.push_back(torque_limit);
    limit_low.push_back(-torque_limit);
    delta.push_back(s.delta);
    sigma.push_back(s.sigma);
    y_desired.push_back(1e3 * s.desired.y());
    y_actual.push_back(1e3 * s.actual.y());
    line_true.push_back(1e3 * s.line_distance);
    line_estimate.push_back(1e3 * s.line_distance_estimate);
    for (int i = 0; i < 2; ++i) tension[i].push_back(-s.chain_tension[i]);
  }
  const std::vector<double> crossings(run.planned_crossings.begin(), run.planned_crossings.end());
  const std::string p = prefix.empty() ? "" : prefix + "-";
  std::vector<std::filesystem::path> files;
  files.push_back(plotSeries(dir / (p + "torques.png"), "Motor torques (applied)", "torque (N·m)",
                             time,
                             {{"motor 1 (A)", torque[0], kMotorColours[0]},
                              {"motor 2 (E)", torque[1], kMotorColours[1]},
                              {"limit", limit_high, QColor(120, 120, 120), Qt::DashLine},
                              {"", limit_low, QColor(120, 120, 120), Qt::DashLine}},
                             crossings));
  files.push_back(plotSeries(
      dir / (p + "joint-errors.png"), "Joint tracking errors q − q_d", "error (deg)", time,
      {{"q1", error[0], kMotorColours[0]}, {"q2", error[1], kMotorColours[1]}}, crossings));
  files.push_back(plotSeries(
      dir / (p + "delta-sigma.png"), "Distance to the Type 2 singularity δ and model blend σ", "1",
      time,
      {{"δ (true)", delta, QColor(40, 40, 40)}, {"σ (τ* weight)", sigma, QColor(44, 160, 44)}},
      crossings));
  files.push_back(plotSeries(dir / (p + "path.png"), "End-effector height", "y (mm)", time,
                             {{"desired", y_desired, QColor(120, 120, 120), Qt::DashLine},
                              {"actual", y_actual, kMotorColours[0]}},
                             crossings));
  // Where a compliant loop parts the estimate from the truth: the signed distance of C from
  // the line through the elbows (its sign the assembly mode), as the plant has it and as the
  // controller's forward kinematics with nominal lengths reads it.
  files.push_back(
      plotSeries(dir / (p + "estimate.png"),
                 "Platform from the singular line: true and estimated (nominal forward kinematics)",
                 "distance (mm)", time,
                 {{"true", line_true, QColor(40, 40, 40)},
                  {"estimated", line_estimate, kMotorColours[0], Qt::DashLine}},
                 crossings));
  files.push_back(plotSeries(
      dir / (p + "chain-loads.png"), "Distal chain compression (0 with rigid links)",
      "compression (N)", time,
      {{"chain B→C", tension[0], kMotorColours[0]}, {"chain D→C", tension[1], kMotorColours[1]}},
      crossings));
  return files;
}

void writeCrossingMap(const std::filesystem::path& file, const CrossingMap& map) {
  constexpr int kMapWidth = 1100, kMapHeight = 480;
  QCustomPlot plot;
  plot.resize(kMapWidth, kMapHeight);
  plot.plotLayout()->clear();
  auto* heading = new QCPTextElement(
      &plot,
      "DexTAR crossing margin: max platform error (mm) of the crossings that worked; red ✗: "
      "did not cross and come back",
      QFont("sans", 11, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, heading);
  auto* subtitle =
      new QCPTextElement(&plot, QString::fromStdString(map.subtitle), QFont("sans", 9));
  plot.plotLayout()->addElement(1, 0, subtitle);
  auto* panels = new QCPLayoutGrid;
  plot.plotLayout()->addElement(2, 0, panels);
  const auto key = [&map](const CrossingMapRow* r) {
    return map.rows_by_stiffness ? r->stiffness_scale : r->crossing_speed;
  };
  auto* scale = new QCPColorScale(&plot);
  // Green to yellow for 0–10 mm of platform error, red for a failed crossing.
  constexpr double kErrorRange = 10.0, kFailed = 12.5;
  QCPColorGradient gradient;
  gradient.setColorStopAt(0.0, QColor(20, 110, 50));
  gradient.setColorStopAt(0.5, QColor(150, 190, 40));
  gradient.setColorStopAt(kErrorRange / kFailed, QColor(235, 200, 40));
  gradient.setColorStopAt(kErrorRange / kFailed + 0.01, QColor(200, 40, 40));
  gradient.setColorStopAt(1.0, QColor(200, 40, 40));
  const int columns = static_cast<int>(map.magnitudes.size());
  int column = 0;
  for (int sign : {1, -1}) {
    std::vector<const CrossingMapRow*> rows;
    for (const CrossingMapRow& r : map.rows)
      if (r.sign == sign) rows.push_back(&r);
    std::sort(rows.begin(), rows.end(),
              [&key](const CrossingMapRow* a, const CrossingMapRow* b) { return key(a) < key(b); });
    if (rows.empty() || columns == 0) continue;
    auto* rect = new QCPAxisRect(&plot);
    panels->addElement(0, column++, rect);
    rect->axis(QCPAxis::atBottom)
        ->setLabel(sign > 0 ? "|η| (N·m), η ∥ [−1, 1] (the paper's sign)"
                            : "|η| (N·m), η ∥ [1, −1]");
    rect->axis(QCPAxis::atLeft)
        ->setLabel(map.rows_by_stiffness ? "row: loop stiffness k_eff × the budget's"
                                         : "row: crossing speed (m/s)");
    auto* colour_map = new QCPColorMap(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    const int n_rows = static_cast<int>(rows.size());
    colour_map->data()->setSize(columns, n_rows);
    colour_map->data()->setRange(QCPRange(0, columns - 1), QCPRange(0, n_rows - 1));
    for (int r = 0; r < n_rows; ++r)
      for (int c = 0; c < columns; ++c) {
        const experiment::CrossingSummary& cell =
            rows[static_cast<std::size_t>(r)]->cells[static_cast<std::size_t>(c)];
        colour_map->data()->setCell(
            c, r, cell.crossed ? std::min(cell.max_position_error_mm, kErrorRange) : kFailed);
        auto* label = new QCPItemText(&plot);
        label->setClipAxisRect(rect);
        label->position->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
        label->position->setCoords(c, r);
        label->setText(cell.crossed ? QString::number(cell.max_position_error_mm, 'f', 1)
                                    : QString("✗"));
        label->setColor(cell.crossed && cell.max_position_error_mm > 4.0 ? Qt::black : Qt::white);
        label->setFont(QFont("sans", 8, cell.crossed ? QFont::Normal : QFont::Bold));
      }
    QSharedPointer<QCPAxisTickerText> x_ticks(new QCPAxisTickerText);
    for (int c = 0; c < columns; ++c)
      x_ticks->addTick(c, QString::number(map.magnitudes[static_cast<std::size_t>(c)]));
    rect->axis(QCPAxis::atBottom)->setTicker(x_ticks);
    QSharedPointer<QCPAxisTickerText> y_ticks(new QCPAxisTickerText);
    for (int r = 0; r < n_rows; ++r)
      y_ticks->addTick(
          r, map.rows_by_stiffness
                 ? QString("×%1").arg(rows[static_cast<std::size_t>(r)]->stiffness_scale)
                 : QString::number(rows[static_cast<std::size_t>(r)]->crossing_speed, 'f', 2));
    rect->axis(QCPAxis::atLeft)->setTicker(y_ticks);
    rect->axis(QCPAxis::atBottom)->setRange(-0.5, columns - 0.5);
    rect->axis(QCPAxis::atLeft)->setRange(-0.5, n_rows - 0.5);
    colour_map->setInterpolate(false);
    colour_map->setGradient(gradient);
    colour_map->setDataRange(QCPRange(0.0, kFailed));
    colour_map->setColorScale(scale);
  }
  panels->addElement(0, column, scale);
  scale->setDataRange(QCPRange(0.0, kFailed));
  scale->setGradient(gradient);
  QSharedPointer<QCPAxisTickerText> scale_ticks(new QCPAxisTickerText);
  for (int mm = 0; mm <= 10; mm += 2) scale_ticks->addTick(mm, QString::number(mm));
  scale_ticks->addTick(kFailed - 0.6, "failed");
  scale->axis()->setTicker(scale_ticks);
  scale->axis()->setLabel("max platform error (mm)");
  save(plot, file, kMapWidth, kMapHeight);
}

}  // namespace nacelle::ui
