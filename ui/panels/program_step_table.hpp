// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A program's steps as a table, one row a step: its kind, pose, time and profile or strategy
// (editable where the step has them), the preview's prediction, and what the last run
// measured beside it. The rows show; the editor owns the program they show. GUI thread.

#include <QString>
#include <QTableWidget>
#include <vector>

#include "panels/program_terms.hpp"
#include "program/program.hpp"

namespace nacelle::ui {

class ProgramStepTable : public QTableWidget {
  Q_OBJECT

 public:
  enum Column { kKind, kX, kY, kTheta, kTime, kDetail, kPeaks, kMeasured, kColumns };

  /// The columns of `terms`' robot: θ only where the pose has one, strategies only where a
  /// step may choose one, the peaks in its commands' unit.
  explicit ProgramStepTable(const ProgramTerms& terms, QWidget* parent = nullptr);

  /// One row a step of `program`, nothing predicted or measured yet.
  void fill(const program::Program& program);
  /// The predictions' text, by row.
  void setPredicted(std::vector<QString> predicted);
  /// Marks the step the preview refused (0-based row, -1 none).
  void markRefused(int row);
  /// The step under way (0-based row, -1 none) in bold, with an arrow.
  void highlight(int row, const program::Program& program);
  /// Cells double-click editable, or not at all (while a program runs).
  void setEditable(bool editable);

  /// A run starts: nothing measured yet.
  void clearMeasured();
  /// A sample of step `row` under way: its peak (N or N·m) kept if the largest so far;
  /// `pausing` says the step is being paused, which its measurement then includes.
  void measure(int row, double peak, bool pausing);
  /// Step `row` is being paused in this run: its measurement includes the pause's stop.
  void markPaused(int row);
  /// The measured peak of step `row` (0-based) in the last run, 0 before any.
  double measuredPeak(int row) const;

 signals:
  /// The operator changed a cell (not the table filling itself).
  void stepEdited(int row, int column);

 private:
  /// The peaks cells of `row`: the prediction, and what was measured when a run has been.
  void showPeaks(int row);

  ProgramTerms terms_;
  bool filling_ = false;
  std::vector<QString> predicted_text_;  ///< by row: the prediction's text
  std::vector<double> measured_peak_;    ///< by row: of the last run (N or N·m), 0 none
  /// By row: the step was paused in the last run, so its measured peak includes the pause's
  /// controlled stop and the resume from where it stopped, which its prediction does not.
  std::vector<bool> measured_paused_;
};

/// Sets what `column` holds of `step` from the operator's `text`, or says in `problem` why the
/// text is not a value the step can take; false if `column` holds nothing editable.
bool editStep(program::Step& step, int column, const QString& text, QString& problem);

}  // namespace nacelle::ui
