#pragma once
// The operator's console: the mechanism in the middle, panels and live plots in docks, the
// machine's state and the loop's health in the status bar. Telemetry is pulled on a 30 Hz
// timer; nothing here computes control. GUI thread.

#include <QElapsedTimer>
#include <QMainWindow>
#include <optional>
#include <vector>

#include "connection/rt_connection.hpp"
#include "model/telemetry_recorder.hpp"
#include "robots/archi/archi_model.hpp"

class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QTimer;

namespace nacelle::ui {

class ComparisonPanel;
class JogPanel;
class LivePlot;
class MachinePanel;
class MechanismView;
class StrategyPanel;
class TrajectoryPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  MainWindow(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent = nullptr);
  ~MainWindow() override;

  MachinePanel* machinePanel() const { return machine_; }
  JogPanel* jogPanel() const { return jog_; }
  TrajectoryPanel* trajectoryPanel() const { return trajectory_; }
  StrategyPanel* strategyPanel() const { return strategy_; }
  ComparisonPanel* comparisonPanel() const { return comparison_; }
  LivePlot* forcePlot() const { return forces_; }
  LivePlot* errorPlot() const { return errors_; }
  std::uint64_t samplesShown() const { return samples_; }
  std::uint64_t samplesMissed() const;
  const link::TelemetrySample& lastSample() const { return last_; }

  /// Starts recording the full-rate telemetry to `file`; false and a message if it cannot.
  bool startRecording(const QString& file);
  RecordingSummary stopRecording();
  TelemetryRecorder& recorder() { return recorder_; }

 protected:
  void closeEvent(QCloseEvent* event) override;
  /// Keyboard jog, application-wide: Ctrl+←/→ x, Ctrl+↑/↓ y, Ctrl+PgUp/PgDn θ; runs while the
  /// key is held and stops on its release (and on focus loss, in the jog panel).
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void drainTelemetry();
  void drainEvents();
  void onConnection(bool connected);
  void log(const QString& text);
  void updateStatusBar();
  void appendEvent(const QString& line);
  void refilterEvents();

  RtConnection& rt_;
  MechanismView* view_;
  MachinePanel* machine_;
  JogPanel* jog_;
  TrajectoryPanel* trajectory_;
  StrategyPanel* strategy_;
  ComparisonPanel* comparison_;
  LivePlot *forces_, *errors_, *null_, *velocities_, *accelerations_;
  std::vector<LivePlot*> plots_;
  QPlainTextEdit* events_;
  QLineEdit* event_filter_;
  QStringList event_lines_;
  QLabel* connection_;
  QWidget* connection_box_;
  int key_jog_ = 0;  // the key that runs the keyboard jog, 0 none
  QLabel *status_state_, *status_loop_, *status_samples_, *status_fps_, *status_recording_;
  TelemetryRecorder recorder_;
  QAction* record_action_ = nullptr;
  QTimer* frame_;
  std::optional<link::TelemetryReader> telemetry_;
  std::optional<link::EventReader> event_reader_;
  link::TelemetrySample last_{};
  std::uint64_t samples_ = 0, previous_cycle_ = 0, missed_before_ = 0;
  QElapsedTimer fps_clock_;
  int frames_ = 0;
  double fps_ = 0.0;
};

}  // namespace nacelle::ui
