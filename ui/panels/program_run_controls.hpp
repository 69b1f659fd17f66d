// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Run / Pause / Resume / Step / Abort of a program, with the runner's progress beside them:
// each enabled when the runner's state and the machine's allow it. Run itself is the panel's
// (it previews again first); the others go straight to the runner. GUI thread.

#include <QWidget>

#include "program/program.hpp"

class QPushButton;

namespace nacelle::ui {

class MessageLine;
class ProgramRunner;
class RtConnection;

class ProgramRunControls : public QWidget {
  Q_OBJECT

 public:
  ProgramRunControls(RtConnection& rt, ProgramRunner& runner, QWidget* parent = nullptr);

  /// Running, pausing or paused: the program is under way and not to be edited.
  bool active() const;
  /// Enables the buttons for the runner's state and the machine's; Run only for a program
  /// with steps whose preview `verdict` allows it, its tooltip saying why not.
  void updateButtons(bool has_steps, const program::ProgramVerdict& verdict);
  /// The runner's message beside the buttons.
  void showProgress();

 signals:
  void runClicked();

 private:
  RtConnection& rt_;
  ProgramRunner& runner_;
  QPushButton *run_, *pause_, *resume_, *step_, *abort_;
  MessageLine* progress_;
};

}  // namespace nacelle::ui
