// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/move_figures.hpp"

#include <array>
#include <stdexcept>

#include <qcustomplot.h>

#include "units/angles.hpp"

namespace nacelle::ui {
namespace {

constexpr int kWidth = 900;
constexpr int kHeight = 420;

struct Series {
  QString name;
  QVector<double> values;
  QColor colour;
};

/// One figure: time on x, the series on y, a legend, saved as PNG.
std::filesystem::path plotSeries(const std::filesystem::path& file, const QString& title,
                                 const QString& y_label, const QVector<double>& time,
                                 const std::vector<Series>& series) {
  QCustomPlot plot;
  plot.resize(kWidth, kHeight);
  plot.plotLayout()->insertRow(0);
  auto* heading = new QCPTextElement(&plot, title, QFont("sans", 11, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, heading);
  for (const Series& s : series) {
    QCPGraph* graph = plot.addGraph();
    graph->setName(s.name);
    QPen pen(s.colour);
    pen.setWidthF(1.5);
    pen.setCosmetic(true);
    graph->setPen(pen);
    graph->setData(time, s.values, true);
  }
  plot.xAxis->setLabel("time (s)");
  plot.yAxis->setLabel(y_label);
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont("sans", 9));
  plot.axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignRight);
  plot.rescaleAxes();
  // A little headroom so the peaks are not drawn on the frame.
  const QCPRange y = plot.yAxis->range();
  const double pad = 0.06 * std::max(y.size(), 1e-9);
  plot.yAxis->setRange(y.lower - pad, y.upper + pad);
  plot.xAxis->grid()->setSubGridVisible(true);
  if (!plot.savePng(QString::fromStdString(file.string()), kWidth, kHeight))
    throw std::runtime_error(file.string() + ": cannot write the PNG");
  return file;
}

const std::array<QColor, 4> kDriveColours = {QColor(31, 119, 180), QColor(214, 39, 40),
                                             QColor(44, 160, 44), QColor(148, 103, 189)};
const std::array<QColor, 3> kAxisColours = {QColor(31, 119, 180), QColor(214, 39, 40),
                                            QColor(40, 40, 40)};

}  // namespace

std::vector<std::filesystem::path> writeMoveFigures(const std::filesystem::path& dir,
                                                    const std::string& prefix,
                                                    const std::string& title,
                                                    const experiment::MoveRun& run,
                                                    bool with_motion) {
  const QString heading = QString::fromStdString(title);
  QVector<double> time;
  std::array<QVector<double>, 3> error, velocity, acceleration;
  std::array<QVector<double>, 4> force, null;
  for (const experiment::MoveSample& s : run.samples) {
    time.push_back(s.time);
    error[0].push_back(1e3 * s.error.x());
    error[1].push_back(1e3 * s.error.y());
    error[2].push_back(units::degrees(s.error.z()));
    for (int a = 0; a < 3; ++a) {
      velocity[static_cast<std::size_t>(a)].push_back(s.velocity[a]);
      acceleration[static_cast<std::size_t>(a)].push_back(s.acceleration[a]);
    }
    for (int i = 0; i < 4; ++i) {
      force[static_cast<std::size_t>(i)].push_back(s.applied[i]);
      null[static_cast<std::size_t>(i)].push_back(s.null_projection[i]);
    }
  }
  const auto drives = [&](const std::array<QVector<double>, 4>& values) {
    std::vector<Series> out;
    for (std::size_t i = 0; i < 4; ++i)
      out.push_back({QString("drive %1").arg(i + 1), values[i], kDriveColours[i]});
    return out;
  };

  std::vector<std::filesystem::path> files;
  const std::string p = prefix.empty() ? "" : prefix + "-";
  files.push_back(plotSeries(dir / (p + "errors.png"), heading + ": Cartesian tracking errors",
                             "error (mm, mm, deg)", time,
                             {{"x (mm)", error[0], kAxisColours[0]},
                              {"y (mm)", error[1], kAxisColours[1]},
                              {"θ (deg)", error[2], kAxisColours[2]}}));
  files.push_back(plotSeries(dir / (p + "forces.png"), heading + ": drive forces", "force (N)",
                             time, drives(force)));
  files.push_back(plotSeries(dir / (p + "null-projection.png"),
                             heading + ": projection of the drive forces on the null space",
                             "force (N)", time, drives(null)));
  if (with_motion) {
    files.push_back(plotSeries(dir / "velocities.png", "Cartesian velocities",
                               "velocity (m/s, m/s, rad/s)", time,
                               {{"dx/dt (m/s)", velocity[0], kAxisColours[0]},
                                {"dy/dt (m/s)", velocity[1], kAxisColours[1]},
                                {"dθ/dt (rad/s)", velocity[2], kAxisColours[2]}}));
    files.push_back(plotSeries(
        dir / "accelerations.png", "Accelerations on x and y", "acceleration (m/s²)", time,
        {{"x", acceleration[0], kAxisColours[0]}, {"y", acceleration[1], kAxisColours[1]}}));
  }
  return files;
}

}  // namespace nacelle::ui
