// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/console_layout.hpp"

#include <QDockWidget>
#include <QMainWindow>
#include <QSplitter>

#include "model/telemetry_model.hpp"
#include "panels/program_panel.hpp"
#include "plots/live_plot.hpp"
#include "plots/telemetry_plots.hpp"
#include "window/dock.hpp"

namespace nacelle::ui {

QDockWidget* addPlotsDock(QMainWindow& window, const TelemetryPlots& plots) {
  auto* stack = new QSplitter(Qt::Vertical, &window);
  for (LivePlot* p : plots.plots()) {
    stack->addWidget(p);
    // One time title, under the stack: on a 768-pixel screen every line counts.
    p->setTimeAxisTitleVisible(p == plots.plots().back());
  }
  return addDock(&window, "Plots", stack, Qt::RightDockWidgetArea, Scroll::kVertical);
}

void feedProgramPanel(ProgramPanel* program, const TelemetryModel& telemetry) {
  QObject::connect(&telemetry, &TelemetryModel::frameReady, program,
                   [program, &telemetry] { program->addFrame(telemetry); });
}

}  // namespace nacelle::ui
