// SPDX-License-Identifier: GPL-3.0-or-later
// DexTAR's console: the five-bar, the crossing and jog panels, four plots (motor torques
// applied and asked, joint errors, the Type 2 distance δ with the weight σ, end-effector
// velocity) and, with the identified model, the program editor.
#include <QDockWidget>
#include <QMainWindow>
#include <cmath>
#include <numbers>

#include "connection/rt_connection.hpp"
#include "model/record_binding.hpp"
#include "model/telemetry_model.hpp"
#include "panels/dextar_panel.hpp"
#include "panels/dextar_preview_pane.hpp"
#include "panels/identify_panel.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/program_panel.hpp"
#include "plots/live_plot.hpp"
#include "plots/telemetry_plots.hpp"
#include "units/angles.hpp"
#include "view/five_bar_view.hpp"
#include "window/console_layout.hpp"
#include "window/dock.hpp"

namespace nacelle::ui {
namespace {

RobotTerms dextarTerms() {
  RobotTerms t;
  t.robot = "dextar";
  t.drives = "motors";
  t.pose = "point";
  t.rotates = false;
  t.actuators = 2;
  t.hand_verb = "turn";
  t.hand_part = "motor";
  t.hand_way = "counter-clockwise";
  t.hand_measure = "angle";
  t.hand_unit = "deg";
  t.hand_scale = 180.0 / std::numbers::pi;
  t.hand_threshold = 3.0;
  t.excitation_periods = 10;
  t.validation_periods = 5;
  t.excitation_period = " × 1 s";
  t.validation_period = " × 0.8 s";
  t.identified_file = "dextar-identified.yaml";
  return t;
}

const JogAxes kDextarJogAxes{
    .names = {"x", "y", "", "motor 1", "motor 2", "", ""},
    .tips = {"", "", "", "", "", "", ""},
    .max_speed = {0.2, 0.2, 0.0, 1.0, 1.0, 0.0, 0.0},
    .speed_tip = "Jog speed, % of 0.2 m/s (x, y) or 1 rad/s (motors)",
    .stepped_axes = 2,
    .step_unit = "m",
    .drives_note = "",
};

void addDextarPlots(QMainWindow& window, ConsoleParts& p, TelemetryModel& telemetry) {
  const QColor* drive = kDriveColour;
  const QColor* axis = kAxisColour;
  p.forces = new LivePlot("motor torque", "N·m",
                          {{"τ1 applied", drive[0]},
                           {"τ2 applied", drive[1]},
                           {"τ1 asked", drive[0].darker(160)},
                           {"τ2 asked", drive[1].darker(160)}},
                          &window);
  p.errors =
      new LivePlot("joint error q − q_d", "deg", {{"q1", drive[0]}, {"q2", drive[1]}}, &window);
  p.singularity = new LivePlot("δ (Type 2 distance) and σ", "",
                               {{"δ", axis[2]}, {"σ (τ* weight)", drive[2]}}, &window);
  p.singularity->setValueAxisTitle("δ, σ");  // both without a unit
  p.velocities =
      new LivePlot("end-effector velocity", "m/s", {{"ẋ", axis[0]}, {"ẏ", axis[1]}}, &window);
  p.forces->setMinimumSpan(0.2);
  p.errors->setMinimumSpan(0.05);
  p.singularity->setMinimumSpan(0.2);
  p.velocities->setMinimumSpan(0.01);
  const double deg = units::degrees(1.0);
  p.plots = new TelemetryPlots(telemetry, &window);
  p.plots->add(p.forces, {{"torque1"}, {"torque2"}, {"torque_asked1"}, {"torque_asked2"}});
  p.plots->add(p.errors, {{"joint_error1", deg}, {"joint_error2", deg}});
  p.plots->add(p.singularity, {{"delta"}, {"sigma"}});
  p.plots->add(p.velocities, {{"velocity_x"}, {"velocity_y"}});
}

}  // namespace

ConsoleParts layOutDextarConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                 const five_bar::FiveBarModel& model, double torque_limit,
                                 const control::FiveBarControlSettings* control) {
  ConsoleParts p;
  p.robot = "dextar";
  p.title = "DexTAR";
  p.direction_check = true;
  auto* view = new FiveBarView(model, torque_limit, &window);
  window.setCentralWidget(view);
  p.view = view;
  p.view_connected = [view](bool connected) { view->setConnected(connected); };
  auto record = std::make_shared<RecordBinding<telemetry::DextarRecord>>(telemetry);
  QObject::connect(&telemetry, &TelemetryModel::frameReady, view, [view, &rt, &telemetry, record] {
    // NaN until nacelle-rt has said (each new zone is a 10 000-point scan: not every frame).
    if (const double zone = rt.setting("alpha") * rt.setting("epsilon"); std::isfinite(zone))
      view->setZone(zone);
    view->show(record->read(telemetry.last()));
  });
  QObject::connect(&telemetry, &TelemetryModel::cleared, view, &FiveBarView::clearTrace);

  p.terms = dextarTerms();
  p.machine = new MachinePanel(rt, p.terms, &window);
  p.jog = new JogPanel(rt, kDextarJogAxes, &window);
  auto* crossing = new DextarPanel(rt, &window);
  p.robot_panels = {crossing};
  p.connection_box = new QWidget(&window);
  addDock(&window, "Connection", p.connection_box, Qt::LeftDockWidgetArea);
  addDock(&window, "Machine", p.machine, Qt::LeftDockWidgetArea);
  QDockWidget* crossing_dock = addDock(&window, "Crossing", crossing, Qt::LeftDockWidgetArea);
  p.jog_dock = addDock(&window, "Jog", p.jog, Qt::LeftDockWidgetArea, Scroll::kBoth,
                       p.jog->takeReasonLine());
  window.tabifyDockWidget(crossing_dock, p.jog_dock);
  crossing_dock->raise();

  addDextarPlots(window, p, telemetry);
  p.plots_dock = addPlotsDock(window, *p.plots);
  if (control != nullptr) {
    p.program = new ProgramPanel(rt, std::make_unique<DextarPreviewPane>(model, *control), &window);
    feedProgramPanel(p.program, telemetry);
    window.tabifyDockWidget(p.plots_dock,
                            addDock(&window, "Program", p.program, Qt::RightDockWidgetArea));
  }
  p.identify = new IdentifyPanel(rt, telemetry, p.terms, &window);
  window.tabifyDockWidget(p.plots_dock, addDock(&window, "Identify", p.identify,
                                                Qt::RightDockWidgetArea, Scroll::kVertical));
  p.plots_dock->raise();
  return p;
}

}  // namespace nacelle::ui
