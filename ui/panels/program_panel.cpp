// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/program_panel.hpp"

#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "connection/rt_connection.hpp"
#include "model/program_runner.hpp"
#include "model/telemetry_model.hpp"
#include "panels/program_editor.hpp"
#include "panels/program_file_io.hpp"
#include "panels/program_preview_pane.hpp"
#include "panels/program_run_controls.hpp"
#include "panels/program_step_table.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

using program::Step;
using program::StepKind;

ProgramPanel::ProgramPanel(RtConnection& rt, std::unique_ptr<ProgramPreviewPane> pane,
                           QWidget* parent)
    : QWidget(parent),
      rt_(rt),
      terms_(pane->terms()),
      pane_(std::move(pane)),
      runner_(new ProgramRunner(rt, this)) {
  auto* layout = new QVBoxLayout(this);
  editor_ = new ProgramEditor(terms_, this);
  table_ = editor_->table();
  editor_->layOut(layout, 3);
  verdict_ = new MessageLine(2, this);
  verdict_->setObjectName("programVerdict");
  layout->addWidget(verdict_);
  if (QWidget* preview = pane_->widget()) layout->addWidget(preview, 2);
  run_controls_ = new ProgramRunControls(rt_, *runner_, this);
  layout->addWidget(run_controls_);
  message_ = new MessageLine(2, this);
  message_->setObjectName("programMessage");
  layout->addWidget(message_);

  connect(editor_, &ProgramEditor::openRequested, this,
          [this] { askOpenProgram(this, [this](const QString& file) { open(file); }); });
  connect(editor_, &ProgramEditor::saveRequested, this,
          [this] { askSaveProgram(this, [this](const QString& file) { save(file); }); });
  connect(editor_, &ProgramEditor::teachRequested, this, &ProgramPanel::teach);
  connect(editor_, &ProgramEditor::stepsChanged, this, &ProgramPanel::stepsChanged);
  connect(editor_, &ProgramEditor::repeatChanged, this, &ProgramPanel::recheck);
  connect(editor_, &ProgramEditor::refused, this,
          [this](const QString& why) { showMessage(why, true); });
  connect(run_controls_, &ProgramRunControls::runClicked, this, &ProgramPanel::run);
  connect(runner_, &ProgramRunner::stateChanged, this, [this] {
    // The step being paused is marked when the pause starts, not by a sample that happens to
    // arrive while it stops: a busy console could see the whole stop in the frame that already
    // says paused (CI under four tests at a time did).
    if (runner_->state() == ProgramRunner::State::kPausing)
      table_->markPaused(runner_->currentStep());
    run_controls_->showProgress();
    updateButtons();
  });
  connect(runner_, &ProgramRunner::stepChanged, this, &ProgramPanel::highlight);
  connect(&rt_, &RtConnection::statusUpdated, this, [this] {
    // The preview runs from where the robot is: again once it rests somewhere else (not at
    // 50 Hz while it moves, and not while the program itself runs).
    const link::Status& s = rt_.status();
    const archi::Pose at(s.pose[0], s.pose[1], s.pose[2]);
    const bool active = runner_->state() == ProgramRunner::State::kRunning ||
                        runner_->state() == ProgramRunner::State::kPausing;
    if (!active && !showing_run_ && s.state != link::MachineState::kMoving &&
        !program().steps.empty() && (at - previewed_from_).norm() > 1e-3)
      recheck();
    updateButtons();
  });
  stepsChanged();
}

ProgramPanel::~ProgramPanel() = default;

const program::Program& ProgramPanel::program() const {
  return editor_->program();
}

QTableWidget* ProgramPanel::table() const {
  return table_;
}

QString ProgramPanel::message() const {
  return message_->text();
}

QString ProgramPanel::verdict() const {
  return verdict_->text();
}

void ProgramPanel::showMessage(const QString& text, bool problem) {
  message_->setText(text);
  message_->setTone(problem ? MessageLine::Tone::kWarning : MessageLine::Tone::kPlain);
}

bool ProgramPanel::open(const QString& file) {
  program::Program opened;
  const ProgramFileOutcome outcome = readProgramFile(file, program().robot, opened);
  if (outcome.ok) setProgram(opened);
  showMessage(outcome.message, !outcome.ok);
  return outcome.ok;
}

bool ProgramPanel::save(const QString& file) {
  const ProgramFileOutcome outcome = writeProgramFile(program(), file);
  showMessage(outcome.message, !outcome.ok);
  return outcome.ok;
}

void ProgramPanel::setProgram(const program::Program& program) {
  editor_->setProgram(program);
}

void ProgramPanel::teach() {
  const link::Status& s = rt_.status();
  Step step;
  step.kind = StepKind::kMove;
  step.pose = archi::Pose(s.pose[0], s.pose[1], terms_.rotates ? s.pose[2] : 0.0);
  step.duration = 1.0;
  editor_->append(step);
  showMessage(QString("taught (%1, %2, %3)")
                  .arg(s.pose[0], 0, 'f', 4)
                  .arg(s.pose[1], 0, 'f', 4)
                  .arg(s.pose[2], 0, 'f', 4),
              false);
}

void ProgramPanel::stepsChanged() {
  showing_run_ = false;
  recheck();
}

double ProgramPanel::measuredPeak(int row) const {
  return table_->measuredPeak(row);
}

void ProgramPanel::addFrame(const TelemetryModel& telemetry) {
  if (command_channels_generation_ != telemetry.channelsGeneration()) {
    command_channels_generation_ = telemetry.channelsGeneration();
    command_channels_.clear();
    for (const std::string& name : terms_.command_channels)
      if (const int k = telemetry.channelIndex(name); k >= 0) command_channels_.push_back(k);
  }
  for (const link::TelemetrySample& s : telemetry.batch()) {
    const ProgramRunner::State st = runner_->state();
    if (st != ProgramRunner::State::kRunning && st != ProgramRunner::State::kPausing) return;
    const int row = runner_->currentStep();
    if (row < 0 || row >= static_cast<int>(program().steps.size())) return;
    const StepKind kind = program().steps[static_cast<std::size_t>(row)].kind;
    if (kind != StepKind::kMove && kind != StepKind::kCrossing) continue;
    double peak = 0.0;
    for (int k : command_channels_) peak = std::max(peak, std::abs(s.channels[k]));
    table_->measure(row, peak, st == ProgramRunner::State::kPausing);
  }
}

void ProgramPanel::recheck() {
  ProgramCheck check = pane_->check(program(), rt_);
  preview_ = std::move(check.preview);
  previewed_from_ = check.from;
  table_->setPredicted(std::move(check.predicted));
  table_->markRefused(preview_.ok ? -1 : preview_.failed_step - 1);
  verdict_->setText(check.verdict);
  if (check.tone) verdict_->setTone(*check.tone);
  // The path for the mechanism view (ARCHI's): start, then every move's goal.
  if (terms_.draws_path) emit pathChanged(goalPath(QPointF(check.from.x(), check.from.y())), -1);
  updateButtons();
}

std::vector<QPointF> ProgramPanel::goalPath(const QPointF& start) const {
  std::vector<QPointF> path{start};
  for (const Step& step : program().steps)
    if (step.kind == StepKind::kMove) path.emplace_back(step.pose.x(), step.pose.y());
  return path.size() > 1 ? path : std::vector<QPointF>{};
}

void ProgramPanel::updateButtons() {
  editor_->setEditable(!run_controls_->active());
  run_controls_->updateButtons(!program().steps.empty(), preview_);
}

void ProgramPanel::highlight(int step) {
  table_->highlight(step, program());
  // The goal under way in the mechanism view: its index among the moves, counted from 1.
  int goal = -1;
  if (step >= 0) {
    goal = 0;
    for (int k = 0; k <= step; ++k)
      if (program().steps[static_cast<std::size_t>(k)].kind == StepKind::kMove) ++goal;
  }
  const QPointF start = preview_.steps.empty() ? QPointF(0.0, 0.0)
                                               : QPointF(preview_.steps.front().from.x(),
                                                         preview_.steps.front().from.y());
  emit pathChanged(goalPath(start), goal);
  run_controls_->showProgress();
}

bool ProgramPanel::run() {
  recheck();  // from where the robot is now
  if (!preview_.ok) {
    showMessage(QString("refused before it ran: %1").arg(QString::fromStdString(preview_.problem)),
                true);
    return false;
  }
  table_->clearMeasured();  // this run's, step by step
  const bool ok = runner_->start(program());
  showing_run_ = ok;
  showMessage(ok ? QString() : runner_->message(), !ok);
  updateButtons();
  return ok;
}

void ProgramPanel::pause() {
  runner_->pause();
}

bool ProgramPanel::resume() {
  return runner_->resume();
}

bool ProgramPanel::step() {
  return runner_->step();
}

void ProgramPanel::abort() {
  runner_->abort();
}

}  // namespace nacelle::ui
