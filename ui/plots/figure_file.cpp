// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/figure_file.hpp"

#include <QSvgGenerator>
#include <stdexcept>

#include <qcustomplot.h>

namespace nacelle::ui {

void writeFigure(QCustomPlot& plot, const std::filesystem::path& png, int width, int height) {
  if (!plot.savePng(QString::fromStdString(png.string()), width, height))
    throw std::runtime_error(png.string() + ": cannot write the PNG");
  std::filesystem::path svg = png;
  svg.replace_extension(".svg");
  QSvgGenerator generator;
  generator.setFileName(QString::fromStdString(svg.string()));
  generator.setSize(QSize(width, height));
  generator.setViewBox(QRect(0, 0, width, height));
  generator.setTitle(QString::fromStdString(png.stem().string()));
  QCPPainter painter;
  // The PNG's size, not the widget's: an offscreen plot has never been laid out.
  if (!painter.begin(&generator)) throw std::runtime_error(svg.string() + ": cannot write the SVG");
  plot.toPainter(&painter, width, height);
  if (!painter.end()) throw std::runtime_error(svg.string() + ": cannot write the SVG");
}

}  // namespace nacelle::ui
