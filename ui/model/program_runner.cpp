// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/program_runner.hpp"

#include "connection/rt_connection.hpp"

namespace nacelle::ui {

using program::StepKind;

ProgramRunner::ProgramRunner(RtConnection& rt, QObject* parent) : QObject(parent), rt_(rt) {
  connect(&rt_, &RtConnection::statusUpdated, this, &ProgramRunner::onStatus);
  connect(&rt_, &RtConnection::connectionChanged, this, [this](bool connected) {
    if (!connected && running_) fail("nacelle-rt lost");
  });
}

QString ProgramRunner::where() const {
  const int total = static_cast<int>(program_.steps.size());
  QString text = QString("step %1 of %2").arg(cursor_->index() + 1).arg(total);
  if (program_.repeat > 1)
    text += QString(", pass %1 of %2").arg(cursor_->pass()).arg(program_.repeat);
  return text;
}

void ProgramRunner::setState(State state) {
  if (state_ == state) return;
  state_ = state;
  emit stateChanged();
}

bool ProgramRunner::start(const program::Program& program) {
  if (running_ && state_ != State::kDone && state_ != State::kFailed) return false;
  program_ = program;
  if (program_.steps.empty()) {
    message_ = "nothing to run: the program has no steps";
    return false;
  }
  cursor_.emplace(program_);
  running_ = true;
  step_once_ = false;
  program_clock_.start();
  setState(State::kRunning);
  emit stepChanged(cursor_->index());
  return sendStep();
}

bool ProgramRunner::sendStep() {
  const program::Step& s = programStep();
  motion_id_ = 0;
  message_ = QString("%1 (%2)").arg(where(), program::stepName(s.kind));
  const std::optional<link::Command> c = common::stepCommand(s);
  if (!c) {  // a dwell: timed here while the robot holds
    dwell_.start();
    emit stateChanged();
    return true;
  }
  // Answered while the window goes on; a reply to a step the operator has paused, aborted or
  // left since is not this step's any more.
  const std::uint64_t request = ++step_request_;
  const bool strategy = s.kind == StepKind::kStrategy;
  rt_.send(
      *c, this,
      [this, request, strategy](const link::Reply& r) {
        if (request != step_request_ || state_ != State::kRunning) return;
        if (r.status != link::ReplyStatus::kAccepted)
          return fail(QString("refused: %1").arg(r.text));
        if (strategy) return next();  // accepted is done
        motion_id_ = r.command_id;
        emit stateChanged();
      },
      3000);
  return state_ == State::kRunning;  // not failed at once (not connected, ring full)
}

void ProgramRunner::next() {
  motion_id_ = 0;
  dwell_done_ms_ = 0;
  if (!cursor_->advance()) {
    running_ = false;
    message_ = QString("done: %1 steps in %2 s")
                   .arg(cursor_->total())
                   .arg(static_cast<double>(program_clock_.elapsed()) / 1000.0, 0, 'f', 1);
    setState(State::kDone);
    emit stepChanged(-1);
    return;
  }
  emit stepChanged(cursor_->index());
  if (step_once_) {
    step_once_ = false;
    message_ = QString("paused before %1").arg(where());
    setState(State::kPaused);
    return;
  }
  sendStep();
}

void ProgramRunner::fail(const QString& why) {
  ++step_request_;
  running_ = false;
  motion_id_ = 0;
  message_ = QString("stopped at %1: %2").arg(where(), why);
  setState(State::kFailed);
  emit stepChanged(-1);
}

void ProgramRunner::onStatus() {
  if (!running_) return;
  const link::Status& s = rt_.status();
  const program::Step& step = programStep();
  if (state_ == State::kPausing) {
    // The stop on the path ends in hold: paused at this step.
    if (s.state == link::MachineState::kEnabled) {
      message_ = QString("paused at %1").arg(where());
      setState(State::kPaused);
    } else if (s.state != link::MachineState::kMoving && s.state != link::MachineState::kStopping) {
      fail(QString("the robot is %1").arg(link::stateName(s.state).data()));
    }
    return;
  }
  if (state_ != State::kRunning) return;
  if (step.kind == StepKind::kDwell) {
    if (const std::string problem = common::dwellProblem(s); !problem.empty()) {
      fail(QString::fromStdString(problem));
      return;
    }
    if (dwell_done_ms_ + dwell_.elapsed() >= static_cast<qint64>(1000.0 * step.duration)) next();
    return;
  }
  const std::uint32_t ended = rt_.motionEnded(motion_id_);
  if (ended == link::MotionResult::kRunning) return;
  if (const std::string problem = common::motionEndProblem(ended, s); !problem.empty())
    fail(QString::fromStdString(problem));
  else
    next();
}

void ProgramRunner::pause() {
  if (state_ != State::kRunning) return;
  if (programStep().kind == StepKind::kDwell) {
    dwell_done_ms_ += dwell_.elapsed();
    message_ = QString("paused at %1").arg(where());
    setState(State::kPaused);
    return;
  }
  // Our own stop: the motion's "stopped" result is expected, not a failure.
  ++step_request_;
  motion_id_ = 0;
  setState(State::kPausing);
  link::Command c{};
  c.type = link::CommandType::kAbort;
  c.flags = 1;  // logged as a pause, not an abort
  rt_.send(c);
  message_ = QString("pausing at %1: stopping on the path").arg(where());
  emit stateChanged();
}

bool ProgramRunner::resume() {
  if (state_ != State::kPaused) return false;
  setState(State::kRunning);
  if (programStep().kind == StepKind::kDwell) {
    dwell_.start();
    return true;
  }
  return sendStep();  // a move goes from where the robot stopped to the same goal
}

bool ProgramRunner::step() {
  if (state_ != State::kPaused) return false;
  step_once_ = true;
  return resume();
}

void ProgramRunner::abort() {
  if (!running_) return;
  link::Command c{};
  c.type = link::CommandType::kAbort;
  rt_.send(c);
  ++step_request_;
  running_ = false;
  motion_id_ = 0;
  message_ = QString("aborted at %1").arg(where());
  setState(State::kIdle);
  emit stepChanged(-1);
}

}  // namespace nacelle::ui
