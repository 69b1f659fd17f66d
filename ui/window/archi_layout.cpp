// SPDX-License-Identifier: GPL-3.0-or-later
// ARCHI's console: the mechanism, the trajectory, jog and strategy panels, five plots (drive
// forces, tracking error, the applied strategy's null-space projection, velocity,
// acceleration), the live comparison and the program editor.
#include <QDockWidget>
#include <QMainWindow>

#include "connection/rt_connection.hpp"
#include "model/record_binding.hpp"
#include "model/telemetry_model.hpp"
#include "panels/archi_preview_pane.hpp"
#include "panels/comparison_panel.hpp"
#include "panels/identify_panel.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/program_panel.hpp"
#include "panels/strategy_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "plots/live_plot.hpp"
#include "plots/telemetry_plots.hpp"
#include "units/angles.hpp"
#include "view/archi_view.hpp"
#include "window/console_layout.hpp"
#include "window/dock.hpp"

namespace nacelle::ui {
namespace {

// An over-actuated robot cannot move one drive alone: a drive jog moves the nacelle the least
// that moves that drive, and the other drives follow. The panel says so.
constexpr const char* kDriveJogTip =
    "moves the nacelle so that drive %1 runs at the jog speed; the other drives follow";
const JogAxes kArchiJogAxes{
    .names = {"x", "y", "θ", "drive 1", "drive 2", "drive 3", "drive 4"},
    .tips = {"", "", "", kDriveJogTip, kDriveJogTip, kDriveJogTip, kDriveJogTip},
    .max_speed = {0.2, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2},
    .speed_tip = "Jog speed, % of 0.2 m/s (x, y, drives) or 1 rad/s (θ)",
    .stepped_axes = 3,
    .step_unit = "m / rad",
    .drives_note = "drive jogs: the nacelle moves, the other drives follow",
};

RobotTerms archiTerms() {
  RobotTerms t;
  t.robot = "archi";
  t.end = "nacelle";
  t.identified_file = "archi-identified.yaml";
  return t;  // the rest is the default: four drives, carriages pushed along +x in mm
}

QString archiNullNote(const TelemetryModel& model, const link::TelemetrySample& s) {
  const int strategy = model.channelIndex("strategy");
  return strategy >= 0 && s.channels[strategy] == 1.0
             ? "min-2 applied: 0 by definition (no null-space part)"
             : QString();
}

void addArchiPlots(QMainWindow& window, ConsoleParts& p, TelemetryModel& telemetry) {
  const QColor* drive = kDriveColour;
  const QColor* axis = kAxisColour;
  p.forces = new LivePlot("drive force", "N",
                          {{"F1", drive[0]}, {"F2", drive[1]}, {"F3", drive[2]}, {"F4", drive[3]}},
                          &window);
  // One unit per axis: θ on its own, right-hand axis.
  p.errors = new LivePlot("tracking error", "mm", "deg",
                          {{"x", axis[0]}, {"y", axis[1]}, {"θ", axis[2], true}}, &window);
  p.null = new LivePlot("null-space projection", "N",
                        {{"n1", drive[0]}, {"n2", drive[1]}, {"n3", drive[2]}, {"n4", drive[3]}},
                        &window);
  p.velocities = new LivePlot("velocity", "m/s", "rad/s",
                              {{"ẋ", axis[0]}, {"ẏ", axis[1]}, {"θ̇", axis[2], true}}, &window);
  p.accelerations = new LivePlot("acceleration", "m/s²", "rad/s²",
                                 {{"ẍ", axis[0]}, {"ÿ", axis[1]}, {"θ̈", axis[2], true}}, &window);
  // At rest a signal is drawn flat within these spans, not magnified to its rounding noise
  // (the null-space projection of min-2 is ±1e-9 N).
  p.forces->setMinimumSpan(20.0);
  p.errors->setMinimumSpan(0.05, 0.05);
  p.null->setMinimumSpan(20.0);
  p.velocities->setMinimumSpan(0.01, 0.05);
  p.accelerations->setMinimumSpan(0.1, 0.5);
  const double mm = 1e3, deg = units::degrees(1.0);
  p.plots = new TelemetryPlots(telemetry, &window);
  p.plots->add(p.forces, {{"F1"}, {"F2"}, {"F3"}, {"F4"}});
  p.plots->add(p.errors, {{"error_x", mm}, {"error_y", mm}, {"error_theta", deg}});
  p.plots->add(p.null, {{"null1"}, {"null2"}, {"null3"}, {"null4"}}, archiNullNote);
  p.plots->add(p.velocities, {{"velocity_x"}, {"velocity_y"}, {"velocity_theta"}});
  p.plots->add(p.accelerations, {{"acceleration_x"}, {"acceleration_y"}, {"acceleration_theta"}});
}

}  // namespace

ConsoleParts layOutArchiConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                const archi::ArchiModel& model) {
  ConsoleParts p;
  p.robot = "archi";
  p.title = "ARCHI";
  p.direction_check = true;
  auto* view = new ArchiView(model, &window);
  window.setCentralWidget(view);
  p.view = view;
  p.view_connected = [view](bool connected) { view->setConnected(connected); };
  auto record = std::make_shared<RecordBinding<telemetry::ArchiRecord>>(telemetry);
  QObject::connect(&telemetry, &TelemetryModel::frameReady, view, [view, &rt, &telemetry, record] {
    view->setFault(rt.status().fault_drives, QString::fromUtf8(rt.status().fault));
    view->show(record->read(telemetry.last()), telemetry.last().time);
  });
  QObject::connect(&telemetry, &TelemetryModel::cleared, view, &ArchiView::clearTrace);

  p.terms = archiTerms();
  p.machine = new MachinePanel(rt, p.terms, &window);
  p.jog = new JogPanel(rt, kArchiJogAxes, &window);
  auto* trajectory = new TrajectoryPanel(rt, model, &window);
  auto* strategy = new StrategyPanel(rt, &window);
  // Where the goal typed in the trajectory panel would put the nacelle, before Run.
  QObject::connect(trajectory, &TrajectoryPanel::goalChanged, view, &ArchiView::setGoalPreview);
  const archi::Pose goal = trajectory->goal();
  view->setGoalPreview(goal.x(), goal.y(), goal.z());
  // Left column, top to bottom: which RT, the machine, then the motion panels as tabs.
  p.connection_box = new QWidget(&window);
  addDock(&window, "Connection", p.connection_box, Qt::LeftDockWidgetArea);
  addDock(&window, "Machine", p.machine, Qt::LeftDockWidgetArea);
  QDockWidget* trajectory_dock =
      addDock(&window, "Trajectory", trajectory, Qt::LeftDockWidgetArea, Scroll::kVertical);
  p.jog_dock = addDock(&window, "Jog", p.jog, Qt::LeftDockWidgetArea, Scroll::kBoth,
                       p.jog->takeReasonLine());
  QDockWidget* strategy_dock = addDock(&window, "Strategy", strategy, Qt::LeftDockWidgetArea);
  window.tabifyDockWidget(trajectory_dock, p.jog_dock);
  window.tabifyDockWidget(p.jog_dock, strategy_dock);
  trajectory_dock->raise();

  // Right: the plots, the comparison and the program as tabs.
  addArchiPlots(window, p, telemetry);
  p.plots_dock = addPlotsDock(window, *p.plots);
  auto* comparison = new ComparisonPanel(rt, telemetry, model, &window);
  p.robot_panels = {trajectory, strategy, comparison};
  QDockWidget* comparison_dock =
      addDock(&window, "Comparison", comparison, Qt::RightDockWidgetArea);
  window.tabifyDockWidget(p.plots_dock, comparison_dock);
  p.program = new ProgramPanel(rt, std::make_unique<ArchiPreviewPane>(model, &window), &window);
  feedProgramPanel(p.program, telemetry);
  QDockWidget* program_dock = addDock(&window, "Program", p.program, Qt::RightDockWidgetArea);
  window.tabifyDockWidget(comparison_dock, program_dock);
  QObject::connect(p.program, &ProgramPanel::pathChanged, view, &ArchiView::setProgramPath);
  p.identify = new IdentifyPanel(rt, telemetry, p.terms, &window);
  QObject::connect(p.identify, &IdentifyPanel::pathChanged, view, &ArchiView::setProgramPath);
  window.tabifyDockWidget(program_dock, addDock(&window, "Identify", p.identify,
                                                Qt::RightDockWidgetArea, Scroll::kVertical));
  p.plots_dock->raise();
  return p;
}

}  // namespace nacelle::ui
