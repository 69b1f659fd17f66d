// SPDX-License-Identifier: GPL-3.0-or-later
// The console of a robot module the console has no layout of its own for: the machine panel
// (enable, e-stop, reset, commissioning), its jog axes and a move to a goal in the coordinates
// it jogs, its settings by name and its telemetry plotted by channel name, one plot per unit,
// from the channel table its nacelle-rt declares.
#include <QDockWidget>
#include <QLabel>
#include <QMainWindow>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "connection/rt_connection.hpp"
#include "link/channel_list.hpp"
#include "model/telemetry_model.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/move_panel.hpp"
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

/// A text the jog panel's axes point at for as long as the program runs (JogAxes holds C
/// strings): each distinct one kept once.
const char* kept(const std::string& text) {
  static std::set<std::string> texts;
  return texts.insert(text).first->c_str();
}

/// The jog panel of the axes the machine declares (channels of kind kJogSpeed), each named as
/// its channel less "jog_", its full slider the speed the channel says, kept up to date (a
/// commissioning mode lowers it). Null when the machine declares none.
JogPanel* addJogPanel(QMainWindow& window, ConsoleParts& p, RtConnection& rt,
                      TelemetryModel& telemetry) {
  JogAxes axes{};
  for (int axis = 0; axis < link::kJogAxisCount; ++axis) {
    axes.names[axis] = "";
    axes.tips[axis] = "";
  }
  std::vector<std::pair<int, std::string>> declared;  // jog axis, its channel
  for (const link::ChannelInfo& c : telemetry.channels()) {
    const int axis = link::jogAxisOf(c);
    if (axis < 0) continue;
    axes.names[axis] = kept(c.name.substr(4));
    declared.emplace_back(axis, c.name);
  }
  if (declared.empty()) return nullptr;
  axes.speed_tip = "Jog speed, % of each axis's top speed (as nacelle-rt declares it now)";
  axes.stepped_axes = 0;  // a module declares no jog steps
  axes.step_unit = "";
  axes.drives_note = "";
  auto* jog = new JogPanel(rt, axes, &window);
  const auto follow = [jog, declared, &telemetry] {
    for (const auto& [axis, channel] : declared)
      jog->setTopSpeed(axis, telemetry.value(telemetry.last(), channel));
  };
  follow();
  QObject::connect(&telemetry, &TelemetryModel::frameReady, jog, follow);
  p.jog = jog;
  p.jog_dock =
      addDock(&window, "Jog", jog, Qt::LeftDockWidgetArea, Scroll::kBoth, jog->takeReasonLine());
  // A move to a goal in the pose coordinates the robot jogs (x, y, θ), beside the jog.
  std::vector<int> coordinates;
  for (const auto& declared_axis : declared)
    if (declared_axis.first < 3) coordinates.push_back(declared_axis.first);
  if (!coordinates.empty()) {
    auto* move = new MovePanel(rt, coordinates, &window);
    QDockWidget* move_dock =
        addDock(&window, "Move", move, Qt::LeftDockWidgetArea, Scroll::kVertical);
    window.tabifyDockWidget(p.jog_dock, move_dock);
    p.jog_dock->raise();
    p.robot_panels.push_back(move);
  }
  return jog;
}

}  // namespace

ConsoleParts layOutModuleConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                 const QString& title) {
  ConsoleParts p;
  p.robot = title;
  p.title = title;
  auto* centre = new QLabel(&window);
  centre->setAlignment(Qt::AlignCenter);
  centre->setWordWrap(true);
  window.setCentralWidget(centre);
  p.terms.robot = p.robot;
  p.machine = new MachinePanel(rt, p.terms, &window);
  p.connection_box = new QWidget(&window);
  addDock(&window, "Connection", p.connection_box, Qt::LeftDockWidgetArea);
  addDock(&window, "Machine", p.machine, Qt::LeftDockWidgetArea);
  const bool jogs = addJogPanel(window, p, rt, telemetry) != nullptr;
  centre->setText(QString("%1: its telemetry is plotted on the right, by channel; %2")
                      .arg(title, jogs ? "jog and move it on the left or with nacelle-ctl"
                                       : "move it with nacelle-ctl"));
  // Its settings by name, from the channel table, as nacelle-ctl set takes them.
  auto* settings = new SettingsPanel(rt, telemetry.channels(), &window);
  addDock(&window, "Settings", settings, Qt::LeftDockWidgetArea);
  p.robot_panels.push_back(settings);
  addChannelPlots(window, p, telemetry);
  p.plots_dock = addPlotsDock(window, *p.plots);
  return p;
}

}  // namespace nacelle::ui
