// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The program being edited, and the editing around its step table: add a dwell, a strategy
// change (ARCHI) or a crossing (DexTAR), a taught move, remove and reorder steps, edit a cell,
// set the repeat count. Open, Save and Teach are its buttons but not its work: it asks for
// them (the file and the robot's pose are the panel's). Its widgets are the panel's children,
// laid into the panel's own column (layOut), so the table shares the column's height with the
// preview's plot as one of its rows. GUI thread.

#include <QObject>

#include "panels/program_terms.hpp"
#include "program/program.hpp"

class QLabel;
class QPushButton;
class QSpinBox;
class QVBoxLayout;
class QWidget;

namespace nacelle::ui {

class ProgramStepTable;

class ProgramEditor : public QObject {
  Q_OBJECT

 public:
  /// Its widgets are children of `panel`.
  ProgramEditor(const ProgramTerms& terms, QWidget* panel);

  /// Adds the buttons' row, the table (with `table_stretch`) and the row below it to `column`.
  void layOut(QVBoxLayout* column, int table_stretch);

  const program::Program& program() const { return program_; }
  void setProgram(const program::Program& program);
  /// Appends `step`, selected.
  void append(const program::Step& step);
  /// Steps, cells and the repeat count editable, or not (while a program runs).
  void setEditable(bool editable);
  ProgramStepTable* table() const { return table_; }

 signals:
  /// The steps changed: the table shows them anew, nothing measured.
  void stepsChanged();
  /// The repeat count changed (the steps did not).
  void repeatChanged();
  /// An edit was refused: `why`, and the step kept its value.
  void refused(const QString& why);
  void openRequested();
  void saveRequested();
  void teachRequested();

 private:
  void refill();
  void onStepEdited(int row, int column);
  void moveSelected(int by);

  ProgramTerms terms_;
  program::Program program_;
  ProgramStepTable* table_;
  QSpinBox* repeat_;
  QLabel* repeat_label_;
  QPushButton *open_, *save_, *teach_, *dwell_, *strategy_, *crossing_, *remove_, *up_, *down_;
};

}  // namespace nacelle::ui
