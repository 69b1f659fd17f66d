// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's plots share one dark look: the axes, ticks, labels and dotted grid in the
// colours of the dark theme. GUI thread.

#include <QColor>
#include <QPen>

#include <qcustomplot.h>

namespace nacelle::ui {

inline const QColor kPlotBackground(30, 32, 36), kPlotForeground(200, 204, 210),
    kPlotGrid(60, 64, 70);

inline void styleAxis(QCPAxis* axis) {
  axis->setBasePen(QPen(kPlotForeground));
  axis->setTickPen(QPen(kPlotForeground));
  axis->setSubTickPen(QPen(kPlotForeground));
  axis->setTickLabelColor(kPlotForeground);
  axis->setLabelColor(kPlotForeground);
  axis->grid()->setPen(QPen(kPlotGrid, 1, Qt::DotLine));
}

}  // namespace nacelle::ui
