// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The operator's console: the mechanism in the middle, panels and live plots in docks, the
// machine's state and the loop's health in the status bar. The robot's layout
// (window/console_layout) builds the drawing, panels and plots; this window adds what both
// robots share and drains the telemetry model on a 30 Hz timer, from which they all draw.
// Nothing here computes control. GUI thread.

#include <QElapsedTimer>
#include <QMainWindow>
#include <optional>
#include <string_view>
#include <vector>

#include "connection/rt_connection.hpp"
#include "control/five_bar_controller.hpp"
#include "model/telemetry_recorder.hpp"
#include "robots/archi/archi_model.hpp"
#include "robots/five_bar/five_bar_model.hpp"
#include "window/console_layout.hpp"

class QAction;
class QPushButton;
class QLabel;
class QTimer;

namespace nacelle::ui {
class ConsoleStatusBar;
class EventLog;
}  // namespace nacelle::ui

class QDockWidget;

namespace nacelle::ui {

class DirectionCheckWindow;
class EstopGuard;
class JogPanel;
class LivePlot;
class MachinePanel;
class ProgramPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  MainWindow(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent = nullptr);
  /// The DexTAR console: five-bar view, crossing panel, torque, joint-error and δ/σ plots.
  /// With `control` (the identified model), a Program tab that previews DexTAR programs.
  MainWindow(RtConnection& rt, const five_bar::FiveBarModel& model, double torque_limit,
             QWidget* parent = nullptr, const control::FiveBarControlSettings* control = nullptr);
  /// Any other robot module's console (its name, as --robot takes it): laid out from the
  /// channels its nacelle-rt declares, so `rt` must be connected first.
  MainWindow(RtConnection& rt, const QString& robot, QWidget* parent = nullptr);
  ~MainWindow() override;

  MachinePanel* machinePanel() const { return parts_.machine; }
  /// The second E-STOP, at the right of the menu bar: no menu or pop-up of the console reaches
  /// there (they drop below the bar), so it stays in view and pressable whatever is open.
  QPushButton* menuBarEstopButton() const { return menu_bar_estop_; }
  JogPanel* jogPanel() const { return parts_.jog; }
  /// The robot's own panel of type `Panel` (ARCHI's TrajectoryPanel, DexTAR's DextarPanel…);
  /// null if its layout has none.
  template <class Panel>
  Panel* robotPanel() const {
    for (QWidget* w : parts_.robot_panels)
      if (auto* panel = qobject_cast<Panel*>(w)) return panel;
    return nullptr;
  }
  LivePlot* forcePlot() const { return parts_.forces; }
  LivePlot* errorPlot() const { return parts_.errors; }
  LivePlot* singularityPlot() const { return parts_.singularity; }
  ProgramPanel* programPanel() const { return parts_.program; }
  /// What every plot, panel and view of this window draws from.
  const TelemetryModel& telemetry() const { return *telemetry_; }
  std::uint64_t samplesShown() const;
  std::uint64_t samplesMissed() const;
  const link::TelemetrySample& lastSample() const;
  /// Channel `name` of the newest sample shown; NaN if nacelle-rt publishes none of that name.
  double lastValue(std::string_view name) const;
  /// The status bar's recording badge ("● REC 00:12  24000 samples"), empty when not recording.
  QString recordingText() const;
  /// Help → About: versions of Nacelle and Qt, the link ABI, the RT attached.
  QString aboutText() const;
  void setPlotsPaused(bool paused);
  /// Machine → Direction check…: opens the window (or brings it forward).
  void openDirectionCheck();
  /// Null until first opened.
  DirectionCheckWindow* directionCheckWindow() const { return direction_check_; }
  LivePlot* nullPlot() const { return parts_.null; }
  const std::vector<LivePlot*>& plots() const;

  /// Closes without asking, whatever the robot does: for SIGTERM, SIGHUP and SIGINT, which do
  /// what Quit does and which no one is there to answer.
  void closeWithoutAsking();

  /// Starts recording the full-rate telemetry to `file`; false and a message if it cannot.
  bool startRecording(const QString& file);
  RecordingSummary stopRecording();
  TelemetryRecorder& recorder();

 signals:
  /// A frame of plots and view was drawn (the 30 Hz tick).
  void frameDrawn();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  void buildShell();  // what every robot's console shares: events, status bar, menus, timer
  void buildFileAndMachineMenus();
  /// One time axis, one pause and one cursor down the stack of plots.
  void linkPlots();
  void buildViewMenu();
  /// The Help's rows for the jog keys of the axes the robot has.
  QString keyJogRows() const;
  void buildHelpMenu();
  /// After the menus: the menu bar's E-STOP, as tall as the bar already is.
  void buildMenuBarEstop();
  /// A modeless note (help, about): the E-STOP stays in reach.
  void showNote(const QString& title, const QString& html);
  void keepMachinePanelInView();
  void stopJogWhenHidden(QDockWidget* jog_dock);
  /// Connected, and the drives on (enabled, moving, stopping).
  bool drivesOn() const;
  /// Restarts the console's nacelle-rt, asking first if its drives are on.
  void askRestart();
  /// What the Restart (or Reconnect) question says, from the state now.
  QString restartQuestionText() const;
  /// Asks whether to quit with the drives on; closes on Yes.
  void askQuit();
  void resetLayout();
  QString layoutKey() const;
  void drainEvents();
  void onConnection(bool connected);
  /// The telemetry model forgot what was shown (`new_rt`: a restarted nacelle-rt).
  void onTelemetryCleared(bool new_rt);
  /// The menu, the status bar and the log once a recording ended (stopped here or by the model).
  void showRecordingEnded(const RecordingSummary& summary);
  void log(const QString& text);
  void updateStatusBar();
  void appendEvent(const QString& line);

  RtConnection& rt_;
  TelemetryModel* telemetry_;  ///< made before the layout, which feeds from it

  ConsoleParts parts_;
  EventLog* event_log_ = nullptr;
  QLabel* connection_;
  QPushButton* restart_button_ = nullptr;  ///< disabled for a machine in HAL
  QAction* restart_action_ = nullptr;
  QPushButton* menu_bar_estop_ = nullptr;
  EstopGuard* estop_guard_ = nullptr;
  ConsoleStatusBar* status_bar_ = nullptr;
  DirectionCheckWindow* direction_check_ = nullptr;
  QAction* record_action_ = nullptr;
  QAction* pause_action_ = nullptr;
  QByteArray default_layout_;
  QByteArray saved_layout_;     ///< the operator's layout, restored at the first show
  bool default_taken_ = false;  ///< default_layout_ taken, at the first show
  QTimer* frame_;
  std::optional<link::EventReader> event_reader_;
  QElapsedTimer connection_clock_;
  bool connection_shown_ = false;  ///< as the connection line last said
  bool close_confirmed_ = false;   ///< answered Yes, or told to close without asking
};

}  // namespace nacelle::ui
