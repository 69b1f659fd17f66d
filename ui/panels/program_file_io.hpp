// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A program's file in the console: the modeless dialogs that pick one (the E-STOP stays in
// reach), and reading and writing it with what the operator is told of it. GUI thread.

#include <QString>
#include <functional>
#include <string>

#include "program/program.hpp"

class QWidget;

namespace nacelle::ui {

/// What became of an open or a save, in the words the panel shows.
struct ProgramFileOutcome {
  bool ok = false;
  QString message;  ///< "opened p.yaml", "cannot save p.yaml: …"
};

/// Shows "Open program" and returns at once; `chosen` gets the file once picked.
void askOpenProgram(QWidget* parent, std::function<void(const QString&)> chosen);
/// Shows "Save program" and returns at once; `chosen` gets the file once picked (and agreed
/// to replace if it exists).
void askSaveProgram(QWidget* parent, std::function<void(const QString&)> chosen);

/// Reads `file` into `program`, a program for `robot` (as --robot names it); `program` is left
/// as it was if the file cannot be used.
ProgramFileOutcome readProgramFile(const QString& file, const std::string& robot,
                                   program::Program& program);
/// Writes `program` to `file`, whole or not at all.
ProgramFileOutcome writeProgramFile(const program::Program& program, const QString& file);

}  // namespace nacelle::ui
