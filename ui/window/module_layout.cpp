// SPDX-License-Identifier: GPL-3.0-or-later
// The console of a robot module the console has no layout of its own for: the machine panel
// (enable, e-stop, reset, commissioning), its settings by name and its telemetry plotted by
// channel name, one plot per unit, from the channel table its nacelle-rt declares.
#include <QDockWidget>
#include <QLabel>
#include <QMainWindow>
#include <algorithm>

#include "connection/rt_connection.hpp"
#include "model/telemetry_model.hpp"
#include "panels/machine_panel.hpp"
#include "panels/settings_panel.hpp"
#include "plots/live_plot.hpp"
#include "plots/telemetry_plots.hpp"
#include "window/console_layout.hpp"
#include "window/dock.hpp"

namespace nacelle::ui {
namespace {

/// One plot per unit, in the order the units first appear; a plot holds at most 8 lines (a
/// legend beyond that is unreadable): the next ones of that unit open another plot.
void addChannelPlots(QMainWindow& window, ConsoleParts& p, TelemetryModel& telemetry) {
  p.plots = new TelemetryPlots(telemetry, &window);
  const std::vector<link::ChannelInfo>& channels = telemetry.channels();
  std::vector<std::pair<std::string, std::vector<std::size_t>>> groups;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& group) {
      return group.first == channels[i].unit && group.second.size() < 8;
    });
    if (g == groups.end()) g = groups.insert(groups.end(), {channels[i].unit, {}});
    g->second.push_back(i);
  }
  for (const auto& [unit, members] : groups) {
    std::vector<LivePlot::Channel> lines;
    std::vector<TelemetryPlots::Trace> traces;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const link::ChannelInfo& c = channels[members[k]];
      lines.push_back(
          {QString::fromStdString(c.name), kDriveColour[k % 4].darker(k < 4 ? 100 : 160)});
      traces.push_back({c.name.c_str()});
    }
    const QString title = unit.empty() ? QString("numbers") : QString::fromStdString(unit);
    auto* plot = new LivePlot(title, QString::fromStdString(unit), lines, &window);
    p.plots->add(plot, std::move(traces));
  }
  // A machine that has declared nothing yet: say so where the plots would be.
  if (groups.empty())
    p.plots->add(new LivePlot("no channels declared by nacelle-rt yet", "", {}, &window), {});
  if (!p.forces) p.forces = p.plots->plots().front();
}

}  // namespace

ConsoleParts layOutModuleConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                 const QString& title) {
  ConsoleParts p;
  p.robot = title;
  p.title = title;
  auto* centre = new QLabel(QString("%1: its telemetry is plotted on the right, by channel; "
                                    "move it with nacelle-ctl")
                                .arg(title),
                            &window);
  centre->setAlignment(Qt::AlignCenter);
  centre->setWordWrap(true);
  window.setCentralWidget(centre);
  p.terms.robot = p.robot;
  p.machine = new MachinePanel(rt, p.terms, &window);
  p.connection_box = new QWidget(&window);
  addDock(&window, "Connection", p.connection_box, Qt::LeftDockWidgetArea);
  addDock(&window, "Machine", p.machine, Qt::LeftDockWidgetArea);
  // Its settings by name, from the channel table, as nacelle-ctl set takes them.
  auto* settings = new SettingsPanel(rt, telemetry.channels(), &window);
  addDock(&window, "Settings", settings, Qt::LeftDockWidgetArea);
  p.robot_panels = {settings};
  addChannelPlots(window, p, telemetry);
  p.plots_dock = addPlotsDock(window, *p.plots);
  return p;
}

}  // namespace nacelle::ui
