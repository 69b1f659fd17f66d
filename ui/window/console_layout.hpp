// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot's console layout: its drawing in the middle, its panels in docks down the left, its
// plots and tabs on the right, each fed from the telemetry model. One function per robot lays
// it out in the main window; the window adds what both share (events, status bar, menus).

#include <QColor>
#include <QString>
#include <functional>
#include <vector>

#include "control/five_bar_controller.hpp"
#include "link/link_layout.hpp"
#include "panels/robot_terms.hpp"
#include "robots/archi/archi_model.hpp"
#include "robots/five_bar/five_bar_model.hpp"

class QDockWidget;
class QMainWindow;
class QWidget;

namespace nacelle::ui {

class IdentifyPanel;
class JogPanel;
class LivePlot;
class MachinePanel;
class ProgramPanel;
class RtConnection;
class TelemetryModel;
class TelemetryPlots;

/// What a layout built. Null where the robot has no such part.
struct ConsoleParts {
  QString robot;                 ///< as --robot takes it ("archi")
  QString title;                 ///< as people write it ("ARCHI")
  bool direction_check = false;  ///< the Machine menu offers the direction check
  RobotTerms terms;              ///< how the shared panels speak of it
  /// The robot's drawing (the central widget), told whether nacelle-rt is connected.
  QWidget* view = nullptr;
  std::function<void(bool connected)> view_connected;
  QWidget* connection_box = nullptr;  ///< filled by the window
  MachinePanel* machine = nullptr;
  JogPanel* jog = nullptr;
  QDockWidget* jog_dock = nullptr;
  /// The robot's own panels (ARCHI's trajectory, strategy and comparison; DexTAR's crossing),
  /// usable only while nacelle-rt is connected.
  std::vector<QWidget*> robot_panels;
  ProgramPanel* program = nullptr;  ///< DexTAR only with its identified model
  IdentifyPanel* identify = nullptr;
  QDockWidget* plots_dock = nullptr;
  TelemetryPlots* plots = nullptr;
  /// DexTAR: forces holds the torques, errors the joint errors.
  LivePlot *forces = nullptr, *errors = nullptr, *null = nullptr, *velocities = nullptr,
           *accelerations = nullptr, *singularity = nullptr;
};

/// The drives' and the axes' colours, the same in every plot and drawing.
inline const QColor kDriveColour[4] = {QColor(79, 195, 247), QColor(239, 83, 80),
                                       QColor(102, 187, 106), QColor(206, 147, 216)};
inline const QColor kAxisColour[3] = {QColor(79, 195, 247), QColor(239, 83, 80),
                                      QColor(230, 230, 230)};

ConsoleParts layOutArchiConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                const archi::ArchiModel& model);
/// With `control` (the identified model), a Program tab that previews DexTAR programs.
ConsoleParts layOutDextarConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                 const five_bar::FiveBarModel& model, double torque_limit,
                                 const control::FiveBarControlSettings* control);

/// Any other robot module's: the machine panel and its channels plotted by name, laid out from
/// the channel table `telemetry` has read (its nacelle-rt must be connected first).
ConsoleParts layOutModuleConsole(QMainWindow& window, RtConnection& rt, TelemetryModel& telemetry,
                                 const QString& title);

/// The plots stacked in a vertical splitter, in a dock on the right; one time title under them.
QDockWidget* addPlotsDock(QMainWindow& window, const TelemetryPlots& plots);
/// The program panel fed by the telemetry: each sample to its running step's measured peak.
void feedProgramPanel(ProgramPanel* program, const TelemetryModel& telemetry);

}  // namespace nacelle::ui
