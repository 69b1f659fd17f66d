// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/program_run_controls.hpp"

#include <QHBoxLayout>
#include <QPushButton>
#include <QVBoxLayout>

#include "connection/rt_connection.hpp"
#include "model/program_runner.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

ProgramRunControls::ProgramRunControls(RtConnection& rt, ProgramRunner& runner, QWidget* parent)
    : QWidget(parent), rt_(rt), runner_(runner) {
  // Rows of the panel's own column: no margins of their own. The progress has a row of its
  // own under the buttons: beside them it had the room of a dozen characters ("step 2 of 6,
  // pas…") and read as cut.
  auto* column = new QVBoxLayout(this);
  column->setContentsMargins(0, 0, 0, 0);
  auto* row = new QHBoxLayout;
  column->addLayout(row);
  run_ = new QPushButton("Run", this);
  pause_ = new QPushButton("Pause", this);
  pause_->setToolTip("A controlled stop on the path; Resume goes on to the same goal");
  resume_ = new QPushButton("Resume", this);
  step_ = new QPushButton("Step", this);
  step_->setToolTip("Run the next step alone, then pause");
  abort_ = new QPushButton("Abort", this);
  for (QPushButton* b : {run_, pause_, resume_, step_, abort_}) row->addWidget(b);
  row->addStretch(1);
  progress_ = new MessageLine(1, this, false);
  progress_->setObjectName("programProgress");
  column->addWidget(progress_);

  connect(run_, &QPushButton::clicked, this, &ProgramRunControls::runClicked);
  connect(pause_, &QPushButton::clicked, this, [this] { runner_.pause(); });
  connect(resume_, &QPushButton::clicked, this, [this] { runner_.resume(); });
  connect(step_, &QPushButton::clicked, this, [this] { runner_.step(); });
  connect(abort_, &QPushButton::clicked, this, [this] { runner_.abort(); });
}

bool ProgramRunControls::active() const {
  const ProgramRunner::State st = runner_.state();
  return st == ProgramRunner::State::kRunning || st == ProgramRunner::State::kPausing ||
         st == ProgramRunner::State::kPaused;
}

void ProgramRunControls::updateButtons(bool has_steps, const program::ProgramVerdict& verdict) {
  const link::Status& s = rt_.status();
  const ProgramRunner::State st = runner_.state();
  const bool enabled = s.state == link::MachineState::kEnabled;
  run_->setEnabled(!active() && has_steps && verdict.ok && enabled);
  run_->setToolTip(!verdict.ok ? QString("refused: %1").arg(QString::fromStdString(verdict.problem))
                               : QString("Run the program from the robot's pose"));
  pause_->setEnabled(st == ProgramRunner::State::kRunning);
  resume_->setEnabled(st == ProgramRunner::State::kPaused && enabled);
  step_->setEnabled(st == ProgramRunner::State::kPaused && enabled);
  abort_->setEnabled(active());
}

void ProgramRunControls::showProgress() {
  progress_->setText(runner_.message());
}

}  // namespace nacelle::ui
