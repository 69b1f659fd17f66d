// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Trajectory programs in the console, ARCHI's and DexTAR's: a table of steps (open and save
// YAML, teach the current pose as a move, add a dwell, a strategy change (ARCHI) or a crossing
// (DexTAR), edit, remove, reorder), the preview along it (ARCHI: every strategy's predicted
// drive forces plotted with the limit drawn, and the answer to "which strategy keeps every
// step under it"; DexTAR: each move's predicted motor torque in the table), and Run / Pause /
// Resume / Step / Abort with the step under way highlighted. The preview is recomputed on every
// edit (a 20-step program takes a few ms); Run refuses a program the preview refuses. GUI thread.

#include <QPointF>
#include <QWidget>
#include <optional>
#include <vector>

#include "control/five_bar_controller.hpp"
#include "link/link_layout.hpp"

#include "program/program.hpp"
#include "program/program_preview.hpp"
#include "robots/archi/archi_dynamics.hpp"

class QCustomPlot;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace nacelle::ui {

class ProgramRunner;
class RtConnection;

class ProgramPanel : public QWidget {
  Q_OBJECT

 public:
  ProgramPanel(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent = nullptr);
  /// DexTAR's: poses [x, y], crossing steps, each move's predicted motor torque (no force
  /// distribution, no plot).
  ProgramPanel(RtConnection& rt, const five_bar::FiveBarModel& model,
               const control::FiveBarControlSettings& control, QWidget* parent = nullptr);

  /// Loads a program file; false and the reason shown if it cannot be used.
  bool open(const QString& file);
  /// Writes the program; false and the reason shown if it cannot.
  bool save(const QString& file);
  void setProgram(const program::Program& program);
  const program::Program& program() const { return program_; }

  /// Appends a move to the robot's current pose (1 s, sine-ramp).
  void teach();
  bool run();
  void pause();
  bool resume();
  bool step();
  void abort();

  /// Every telemetry sample, in order: while a program runs, each step's measured peak drive
  /// force (DexTAR: motor torque) is kept and shown beside its prediction.
  void addSample(const link::TelemetrySample& sample);
  /// The measured peak of step `row` (0-based) in the last run, 0 before any.
  double measuredPeak(int row) const;
  const program::ProgramPreview& preview() const { return preview_; }
  QTableWidget* table() const { return table_; }
  ProgramRunner& runner() { return *runner_; }
  QString message() const;
  /// "under 750 N throughout: min-2, min-inf"
  QString verdict() const;

 signals:
  /// Where C goes: start, then each move's goal (m); the goal being moved to, -1 none.
  void pathChanged(const std::vector<QPointF>& points, int current);

 private:
  void build();
  void recheckDextar();
  void askOpen();
  void refill();
  void recheck();
  void onCellChanged(int row, int column);
  void updateButtons();
  void highlight(int step);
  /// The peaks cell of `row`: the prediction, and what was measured when a run has been.
  void showPeaks(int row);
  void showMessage(const QString& text, bool problem);
  archi::Pose startPose() const;

  RtConnection& rt_;
  std::optional<archi::ArchiDynamics> dynamics_;        // ARCHI
  std::optional<control::FiveBarController> five_bar_;  // DexTAR
  bool dextar_ = false;
  program::Program program_;
  program::ProgramPreview preview_;
  ProgramRunner* runner_;
  QTableWidget* table_;
  QSpinBox* repeat_;
  QCustomPlot* plot_;
  class MessageLine *verdict_, *message_, *progress_;
  QPushButton *open_, *save_, *teach_, *dwell_, *strategy_, *crossing_, *remove_, *up_, *down_;
  QPushButton *run_, *pause_, *resume_, *step_, *abort_;
  bool filling_ = false;
  std::vector<QString> predicted_text_;  ///< by row: the prediction's text
  std::vector<double> measured_peak_;    ///< by row: of the last run (N or N·m), 0 none
  /// By row: the step was paused in the last run, so its measured peak includes the pause's
  /// controlled stop and the resume from where it stopped, which its prediction does not.
  std::vector<bool> measured_paused_;
  /// A run's measurements are shown beside the preview it ran with: not re-previewed from
  /// wherever the robot rests afterwards, until the program is edited or run again.
  bool showing_run_ = false;
  archi::Pose previewed_from_ = archi::Pose::Zero();
};

}  // namespace nacelle::ui
