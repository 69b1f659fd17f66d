// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Runs a trajectory program on nacelle-rt from the console, one step at a time, driven by the
// status updates (never a blocking wait): a move is sent and the next step starts when
// nacelle-rt reports it done; a dwell holds while the robot stays enabled; a strategy step is
// sent and accepted. Pause is a controlled stop on the path; Resume moves from where the robot
// stopped to the same step's goal and goes on; Step runs one step and pauses. Anything else
// that ends a motion (e-stop, fault, another client's abort) ends the program, saying so.
// GUI thread.

#include <QElapsedTimer>
#include <QObject>
#include <QString>

#include <optional>

#include "common/program_execution.hpp"
#include "program/program.hpp"

namespace nacelle::ui {

class RtConnection;

class ProgramRunner : public QObject {
  Q_OBJECT

 public:
  enum class State { kIdle, kRunning, kPausing, kPaused, kDone, kFailed };

  explicit ProgramRunner(RtConnection& rt, QObject* parent = nullptr);

  /// From the first step; false (and message()) if there is none. A step nacelle-rt refuses
  /// fails the program when its reply comes (state kFailed, message() says why).
  bool start(const program::Program& program);
  /// A controlled stop on the path; the program waits at the current step.
  void pause();
  /// Goes on from the current step (a move from where the robot is to that step's goal).
  bool resume();
  /// Runs the current step alone, then pauses.
  bool step();
  /// Stops the motion and the program.
  void abort();

  State state() const { return state_; }
  /// 0-based index of the step running (or paused at) in its pass; -1 when idle.
  int currentStep() const { return running_ && cursor_ ? cursor_->index() : -1; }
  int pass() const { return cursor_ ? cursor_->pass() : 1; }
  /// "step 3 of 6, pass 1 of 2", "done: 12 steps in 6.3 s", "stopped at step 2: e-stop".
  QString message() const { return message_; }

 signals:
  void stepChanged(int index);
  void stateChanged();

 private:
  void onStatus();
  /// Sends the current step (a refusal, when it comes, fails the program); false if it could
  /// not be sent.
  bool sendStep();
  void next();
  void fail(const QString& why);
  void setState(State state);
  QString where() const;
  const program::Step& programStep() const { return cursor_->step(); }

  RtConnection& rt_;
  program::Program program_;
  State state_ = State::kIdle;
  bool running_ = false;    ///< a program is loaded into the run (paused included)
  bool step_once_ = false;  ///< pause after the current step
  std::optional<common::ProgramCursor> cursor_;  ///< over program_
  std::uint64_t motion_id_ = 0;                  ///< the motion of the current step, 0 none
  std::uint64_t step_request_ = 0;  ///< the step sent last: an older step's reply is ignored
  QElapsedTimer dwell_, program_clock_;
  qint64 dwell_done_ms_ = 0;  ///< of the current dwell, before a pause
  QString message_;
};

}  // namespace nacelle::ui
