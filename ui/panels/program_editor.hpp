// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The program being edited, and the editing around its step table: add a dwell, a strategy
// change (ARCHI) or a crossing (DexTAR), a taught move, remove and reorder steps, edit a cell,
// set the repeat count. Open, Save and Teach are its buttons but not its work: it asks for
// them (the file and the robot's pose are the panel's). GUI thread.

#include <QWidget>

#include "program/program.hpp"

class QPushButton;
class QSpinBox;

namespace nacelle::ui {

class ProgramStepTable;

class ProgramEditor : public QWidget {
  Q_OBJECT

 public:
  ProgramEditor(bool dextar, const std::string& robot, QWidget* parent = nullptr);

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

  program::Program program_;
  ProgramStepTable* table_;
  QSpinBox* repeat_;
  QPushButton *open_, *save_, *teach_, *dwell_, *strategy_, *crossing_, *remove_, *up_, *down_;
};

}  // namespace nacelle::ui
