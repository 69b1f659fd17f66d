// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The operator's console: the mechanism in the middle, panels and live plots in docks, the
// machine's state and the loop's health in the status bar. Telemetry is pulled on a 30 Hz
// timer; nothing here computes control. GUI thread.

#include <QElapsedTimer>
#include <QMainWindow>
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "connection/rt_connection.hpp"
#include "control/five_bar_controller.hpp"
#include "model/telemetry_recorder.hpp"
#include "robots/archi/archi_model.hpp"
#include "robots/five_bar/five_bar_model.hpp"

class QAction;
class QPushButton;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QTimer;

namespace nacelle::ui {
class ConsoleStatusBar;
class EventLog;
}  // namespace nacelle::ui

class QDockWidget;

namespace nacelle::ui {

class ComparisonPanel;
class EstopGuard;
class JogPanel;
class LivePlot;
class MachinePanel;
class ProgramPanel;
class MechanismView;
class FiveBarView;
class DextarPanel;
class StrategyPanel;
class TrajectoryPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  MainWindow(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent = nullptr);
  /// The DexTAR console: five-bar view, crossing panel, torque, joint-error and δ/σ plots.
  /// With `control` (the identified model), a Program tab that previews DexTAR programs.
  MainWindow(RtConnection& rt, const five_bar::FiveBarModel& model, double torque_limit,
             QWidget* parent = nullptr, const control::FiveBarControlSettings* control = nullptr);
  ~MainWindow() override;

  MachinePanel* machinePanel() const { return machine_; }
  JogPanel* jogPanel() const { return jog_; }
  TrajectoryPanel* trajectoryPanel() const { return trajectory_; }
  StrategyPanel* strategyPanel() const { return strategy_; }
  ComparisonPanel* comparisonPanel() const { return comparison_; }
  LivePlot* forcePlot() const { return forces_; }
  LivePlot* errorPlot() const { return errors_; }
  LivePlot* singularityPlot() const { return singularity_; }
  DextarPanel* dextarPanel() const { return dextar_panel_; }
  ProgramPanel* programPanel() const { return program_; }
  std::uint64_t samplesShown() const { return samples_; }
  std::uint64_t samplesMissed() const;
  const link::TelemetrySample& lastSample() const { return last_; }
  /// The status bar's recording badge ("● REC 00:12  24000 samples"), empty when not recording.
  QString recordingText() const;
  /// Help → About: versions of Nacelle and Qt, the link ABI, the RT attached.
  QString aboutText() const;
  void setPlotsPaused(bool paused);
  LivePlot* nullPlot() const { return null_; }
  const std::vector<LivePlot*>& plots() const { return plots_; }

  /// Starts recording the full-rate telemetry to `file`; false and a message if it cannot.
  bool startRecording(const QString& file);
  RecordingSummary stopRecording();
  TelemetryRecorder& recorder() { return recorder_; }

 signals:
  /// A frame of plots and view was drawn (the 30 Hz tick).
  void frameDrawn();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildShell();  // what both robots' consoles share: events, status bar, menus, timer
  void buildViewMenu();
  void buildHelpMenu();
  /// A modeless note (help, about): the E-STOP stays in reach.
  void showNote(const QString& title, const QString& html);
  void keepMachinePanelInView();
  void stopJogWhenHidden(QDockWidget* jog_dock);
  /// Restarts the console's nacelle-rt, asking first if its drives are on.
  void askRestart();
  void resetLayout();
  /// Forgets every plotted sample (a new nacelle-rt, a clock that went back).
  void clearPlots();
  QString layoutKey() const;
  void appendDextar(const link::TelemetrySample& s);
  void drainTelemetry();
  void drainEvents();
  void onConnection(bool connected);
  void log(const QString& text);
  void updateStatusBar();
  void appendEvent(const QString& line);

  RtConnection& rt_;
  bool dextar_ = false;
  MechanismView* view_ = nullptr;
  FiveBarView* five_bar_view_ = nullptr;
  MachinePanel* machine_ = nullptr;
  JogPanel* jog_ = nullptr;
  TrajectoryPanel* trajectory_ = nullptr;
  StrategyPanel* strategy_ = nullptr;
  ComparisonPanel* comparison_ = nullptr;
  DextarPanel* dextar_panel_ = nullptr;
  ProgramPanel* program_ = nullptr;
  QDockWidget* plots_dock_ = nullptr;
  // DexTAR: forces_ holds the torques, errors_ the joint errors.
  LivePlot *forces_ = nullptr, *errors_ = nullptr, *null_ = nullptr, *velocities_ = nullptr,
           *accelerations_ = nullptr, *singularity_ = nullptr;
  std::vector<LivePlot*> plots_;
  EventLog* event_log_ = nullptr;
  QLabel* connection_;
  QPushButton* restart_button_ = nullptr;  ///< disabled for a machine in HAL
  QAction* restart_action_ = nullptr;
  QWidget* connection_box_;
  EstopGuard* estop_guard_ = nullptr;
  ConsoleStatusBar* status_bar_ = nullptr;
  TelemetryRecorder recorder_;
  QAction* record_action_ = nullptr;
  QAction* pause_action_ = nullptr;
  QByteArray default_layout_;
  qint64 shown_rt_pid_ = 0;        ///< the nacelle-rt whose samples the plots hold
  double last_time_ = -1.0;        ///< RT time of the newest sample plotted
  double last_motion_time_ = 0.0;  ///< RT time of the newest sample moving or stopping
  QTimer* frame_;
  std::optional<link::TelemetryReader> telemetry_;
  std::optional<link::EventReader> event_reader_;
  link::TelemetrySample last_{};
  std::uint64_t samples_ = 0, previous_cycle_ = 0, missed_before_ = 0;
  QElapsedTimer connection_clock_;
  bool connection_shown_ = false;  ///< as the connection line last said
};

}  // namespace nacelle::ui
