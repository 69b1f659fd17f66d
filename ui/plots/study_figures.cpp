// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/study_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <qcustomplot.h>

#include "plots/figure_file.hpp"

namespace nacelle::ui {
namespace {

constexpr int kPanelWidth = 560, kHeight = 600;

/// Sorted distinct values (grid coordinates, to 0.1 mm).
std::vector<double> distinct(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-4; }),
               values.end());
  return values;
}

int indexOf(const std::vector<double>& grid, double v) {
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (std::abs(grid[i] - v) < 1e-4) return static_cast<int>(i);
  return -1;
}

}  // namespace

void writeWorkspaceMap(const std::filesystem::path& file, const WorkspaceMap& map) {
  std::vector<double> xs, ys;
  for (const WorkspaceGoal& g : map.goals) {
    xs.push_back(g.x);
    ys.push_back(g.y);
  }
  xs = distinct(xs);
  ys = distinct(ys);
  if (xs.size() < 2 || ys.size() < 2 || map.strategies.empty())
    throw std::runtime_error("a workspace map needs goals on a grid of at least 2 × 2");
  const int columns = static_cast<int>(xs.size()), rows = static_cast<int>(ys.size());

  QCustomPlot plot;
  const int width = kPanelWidth * static_cast<int>(map.strategies.size()) + 120;
  plot.resize(width, kHeight);
  plot.plotLayout()->clear();
  auto* title =
      new QCPTextElement(&plot, QString::fromStdString(map.title), QFont("sans", 12, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, title);
  plot.plotLayout()->addElement(
      1, 0, new QCPTextElement(&plot, QString::fromStdString(map.subtitle), QFont("sans", 9)));
  auto* panels = new QCPLayoutGrid;
  plot.plotLayout()->addElement(2, 0, panels);

  // Diverging around 1 (min-2's peak): −30 % deep blue … +30 % deep red; grey for no data.
  constexpr double kSpan = 0.3;
  QCPColorGradient gradient;
  gradient.setColorStopAt(0.0, QColor(30, 80, 200));
  gradient.setColorStopAt(0.25, QColor(240, 240, 240));
  gradient.setColorStopAt(0.5, QColor(210, 40, 40));
  gradient.setColorStopAt(0.5001, QColor(90, 90, 90));
  gradient.setColorStopAt(1.0, QColor(90, 90, 90));
  // Ratios 1 ± kSpan take the gradient's first half; "did not run" (1 + 3 kSpan) its grey end.
  const QCPRange data_range(1.0 - kSpan, 1.0 + 3.0 * kSpan);
  const double no_data = 1.0 + 3.0 * kSpan;

  auto* scale = new QCPColorScale(&plot);
  for (std::size_t k = 0; k < map.strategies.size(); ++k) {
    auto* rect = new QCPAxisRect(&plot);
    panels->addElement(0, static_cast<int>(k), rect);
    QCPAxis* x_axis = rect->axis(QCPAxis::atBottom);
    QCPAxis* y_axis = rect->axis(QCPAxis::atLeft);
    x_axis->setLabel(
        QString("goal x (m) — %1 against min-2").arg(QString::fromStdString(map.strategies[k])));
    y_axis->setLabel("goal y (m)");
    auto* colours = new QCPColorMap(x_axis, y_axis);
    colours->data()->setSize(columns, rows);
    colours->data()->setRange(QCPRange(xs.front(), xs.back()), QCPRange(ys.front(), ys.back()));
    for (int c = 0; c < columns; ++c)
      for (int r = 0; r < rows; ++r) colours->data()->setCell(c, r, no_data);
    for (const WorkspaceGoal& g : map.goals) {
      const int c = indexOf(xs, g.x), r = indexOf(ys, g.y);
      if (c < 0 || r < 0) continue;
      auto* label = new QCPItemText(&plot);
      label->setClipAxisRect(rect);
      label->position->setAxes(x_axis, y_axis);
      label->position->setCoords(g.x, g.y);
      label->setFont(QFont("sans", 7));
      if (g.ran && k < g.ratio_to_min2.size() && std::isfinite(g.ratio_to_min2[k])) {
        const double ratio = g.ratio_to_min2[k];
        colours->data()->setCell(c, r, std::clamp(ratio, 1.0 - kSpan, 1.0 + kSpan));
        const long percent = std::lround(100.0 * (ratio - 1.0));
        label->setText(percent > 0 ? QString("+%1").arg(percent) : QString::number(percent));
        label->setColor(std::abs(ratio - 1.0) > 0.18 ? Qt::white : Qt::black);
      } else {
        label->setText(g.status == "unreachable"  ? "u"
                       : g.status == "too-fast"   ? "s"
                       : g.status == "over-force" ? "f"
                                                  : "·");
        label->setColor(QColor(200, 200, 200));
      }
    }
    const double dx = (xs.back() - xs.front()) / std::max(1, columns - 1);
    const double dy = (ys.back() - ys.front()) / std::max(1, rows - 1);
    x_axis->setRange(xs.front() - 0.5 * dx, xs.back() + 0.5 * dx);
    y_axis->setRange(ys.front() - 0.5 * dy, ys.back() + 0.5 * dy);
    colours->setInterpolate(false);
    colours->setGradient(gradient);
    colours->setDataRange(data_range);
    colours->setColorScale(scale);
    // The start of every move.
    auto* start = new QCPItemText(&plot);
    start->setClipAxisRect(rect);
    start->position->setAxes(x_axis, y_axis);
    start->position->setCoords(map.start_x, map.start_y);
    start->setText("◆ start");
    start->setFont(QFont("sans", 9, QFont::Bold));
    start->setColor(QColor(20, 20, 20));
  }
  panels->addElement(0, static_cast<int>(map.strategies.size()), scale);
  scale->setDataRange(data_range);
  scale->setGradient(gradient);
  QSharedPointer<QCPAxisTickerText> ticks(new QCPAxisTickerText);
  for (int pct = -30; pct <= 30; pct += 10)
    ticks->addTick(1.0 + pct / 100.0, QString("%1%2 %").arg(pct > 0 ? "+" : "").arg(pct));
  ticks->addTick(no_data - 0.15, "did not run");
  scale->axis()->setTicker(ticks);
  scale->axis()->setLabel("peak drive force against min-2's, same move");
  writeFigure(plot, file, width, kHeight);
}

namespace {

/// The value at fraction `q` of the sorted `v` (linear between ranks).
double quantile(const std::vector<double>& v, double q) {
  const double at = q * static_cast<double>(v.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (at - static_cast<double>(below)) * (v[above] - v[below]);
}

/// A box per strategy of `values` on `rect`, the draws as dots spread beside it.
void boxes(QCPAxisRect* rect, const std::vector<std::string>& names,
           const std::vector<std::vector<double>>& values, const QString& label) {
  QCPAxis* x = rect->axis(QCPAxis::atBottom);
  QCPAxis* y = rect->axis(QCPAxis::atLeft);
  QSharedPointer<QCPAxisTickerText> ticks(new QCPAxisTickerText);
  auto* box = new QCPStatisticalBox(x, y);
  box->setWidth(0.35);
  box->setBrush(QColor(66, 165, 245, 90));
  auto* dots = new QCPGraph(x, y);
  dots->setLineStyle(QCPGraph::lsNone);
  dots->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(30, 30, 30, 120), 3));
  double low = INFINITY, high = -INFINITY;
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k) {
    std::vector<double> v;
    for (const double value : values[k])
      if (std::isfinite(value)) v.push_back(value);
    const double key = static_cast<double>(k + 1);
    ticks->addTick(key, QString::fromStdString(names[k]) + QString("\n%1 draws").arg(v.size()));
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    box->addData(key, v.front(), quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75), v.back());
    for (std::size_t i = 0; i < v.size(); ++i)  // beside the box, spread by rank
      dots->addData(key + 0.25 + 0.12 * static_cast<double>(i) / static_cast<double>(v.size()),
                    v[i]);
    low = std::min(low, v.front());
    high = std::max(high, v.back());
  }
  x->setTicker(ticks);
  x->setRange(0.4, static_cast<double>(names.size()) + 0.7);
  y->setLabel(label);
  if (std::isfinite(low)) {
    const double pad = std::max(0.05 * (high - low), 1e-3 * std::max(1.0, std::abs(high)));
    y->setRange(low - pad, high + pad);
  }
}

}  // namespace

void writePeakDistribution(const std::filesystem::path& file, const PeakDistribution& d) {
  if (d.strategies.empty() || d.peaks.size() != d.strategies.size())
    throw std::runtime_error("a peak distribution needs each strategy's peaks");
  QCustomPlot plot;
  const int width = 2 * kPanelWidth;
  plot.resize(width, kHeight);
  plot.plotLayout()->clear();
  plot.plotLayout()->addElement(
      0, 0,
      new QCPTextElement(&plot, QString::fromStdString(d.title), QFont("sans", 12, QFont::Bold)));
  plot.plotLayout()->addElement(
      1, 0, new QCPTextElement(&plot, QString::fromStdString(d.subtitle), QFont("sans", 9)));
  auto* panels = new QCPLayoutGrid;
  plot.plotLayout()->addElement(2, 0, panels);
  auto* left = new QCPAxisRect(&plot);
  auto* right = new QCPAxisRect(&plot);
  panels->addElement(0, 0, left);
  panels->addElement(0, 1, right);
  boxes(left, d.strategies, d.peaks, "peak drive force (N)");
  boxes(right, d.strategies, d.ratios, "peak against min-2's on the same robot");
  writeFigure(plot, file, width, kHeight);
}

}  // namespace nacelle::ui
