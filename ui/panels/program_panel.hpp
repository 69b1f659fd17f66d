// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Trajectory programs in the console, ARCHI's and DexTAR's: a table of steps (open and save
// YAML, teach the current pose as a move, add a dwell, a strategy change (ARCHI) or a crossing
// (DexTAR), edit, remove, reorder), the preview along it (ARCHI: every strategy's predicted
// drive forces plotted with the limit drawn, and the answer to "which strategy keeps every
// step under it"; DexTAR: each move's predicted motor torque in the table), and Run / Pause /
// Resume / Step / Abort with the step under way highlighted. The preview is recomputed on every
// edit (a 20-step program takes a few ms); Run refuses a program the preview refuses. GUI thread.
//
// The panel composes them: the editor (panels/program_editor, its table
// panels/program_step_table), the file (panels/program_file_io), the robot's preview
// (each robot's panels/*_preview_pane) and the run controls
// (panels/program_run_controls); it keeps what joins them: the preview against the robot's
// pose, the run's measurements, the path for the mechanism view.

#include <QPointF>
#include <QWidget>
#include <cstdint>
#include <memory>
#include <vector>

#include "control/five_bar_controller.hpp"
#include "link/link_layout.hpp"

#include "panels/program_terms.hpp"
#include "program/program.hpp"
#include "program/program_preview.hpp"
#include "robots/archi/archi_dynamics.hpp"

class QTableWidget;

namespace nacelle::ui {

class MessageLine;
class ProgramEditor;
class ProgramPreviewPane;
class ProgramRunControls;
class ProgramRunner;
class ProgramStepTable;
class RtConnection;
class TelemetryModel;

class ProgramPanel : public QWidget {
  Q_OBJECT

 public:
  /// The panel around a robot's preview `pane` (its panels/*_preview_pane), which also says
  /// what its programs are (ProgramTerms).
  ProgramPanel(RtConnection& rt, std::unique_ptr<ProgramPreviewPane> pane,
               QWidget* parent = nullptr);
  ~ProgramPanel() override;

  /// Loads a program file; false and the reason shown if it cannot be used.
  bool open(const QString& file);
  /// Writes the program; false and the reason shown if it cannot.
  bool save(const QString& file);
  void setProgram(const program::Program& program);
  const program::Program& program() const;

  /// Appends a move to the robot's current pose (1 s, sine-ramp).
  void teach();
  bool run();
  void pause();
  bool resume();
  bool step();
  void abort();

  /// Every frame's telemetry, in order: while a program runs, each step's measured peak drive
  /// force (DexTAR: motor torque) is kept and shown beside its prediction.
  void addFrame(const TelemetryModel& telemetry);
  /// The measured peak of step `row` (0-based) in the last run, 0 before any.
  double measuredPeak(int row) const;
  const program::ProgramPreview& preview() const { return preview_; }
  QTableWidget* table() const;
  ProgramRunner& runner() { return *runner_; }
  QString message() const;
  /// "under 750 N throughout: min-2, min-inf"
  QString verdict() const;

 signals:
  /// Where C goes: start, then each move's goal (m); the goal being moved to, -1 none.
  void pathChanged(const std::vector<QPointF>& points, int current);

 private:
  void askSave();
  /// The steps changed: the last run's figures no longer apply; preview again.
  void stepsChanged();
  void recheck();
  void updateButtons();
  void highlight(int step);
  void showMessage(const QString& text, bool problem);
  /// Where C goes for the mechanism view: `start`, then each move's goal; none for no move.
  std::vector<QPointF> goalPath(const QPointF& start) const;

  RtConnection& rt_;
  ProgramTerms terms_;
  std::vector<int> command_channels_;  ///< the drives' commands in the sample (addFrame)
  std::uint64_t command_channels_generation_ = ~std::uint64_t{0};
  std::unique_ptr<ProgramPreviewPane> pane_;
  program::ProgramPreview preview_;
  ProgramRunner* runner_;
  ProgramEditor* editor_;
  ProgramStepTable* table_;
  MessageLine *verdict_, *message_;
  ProgramRunControls* run_controls_;
  /// A run's measurements are shown beside the preview it ran with: not re-previewed from
  /// wherever the robot rests afterwards, until the program is edited or run again.
  bool showing_run_ = false;
  archi::Pose previewed_from_ = archi::Pose::Zero();
};

}  // namespace nacelle::ui
