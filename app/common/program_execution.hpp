// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running a trajectory program on nacelle-rt, what every client that runs one shares (the
// console's runner, nacelle-ctl program run; each wrote it once): what a step asks of nacelle-rt,
// the walk through steps and passes, the rule a dwell holds by, and what a motion's end means.
// The clients keep only their own way of waiting (the console's events, nacelle-ctl's loop).

#include <optional>
#include <string>

#include "link/command_names.hpp"
#include "link/link_layout.hpp"
#include "link/link_names.hpp"
#include "program/program.hpp"

namespace nacelle::common {

/// The command that runs `step` on nacelle-rt: a move, the crossing preset, a strategy switch.
/// None for a dwell, which the client times itself while the robot holds.
inline std::optional<link::Command> stepCommand(const program::Step& step) {
  link::Command c{};
  switch (step.kind) {
    case program::StepKind::kMove:
      c.type = link::CommandType::kMoveTo;
      for (int i = 0; i < 3; ++i) c.pose[i] = step.pose[i];
      c.duration = step.duration;
      c.profile = static_cast<std::int32_t>(step.profile);
      return c;
    case program::StepKind::kCrossing:
      return link::presetCommand("dextar-crossing");
    case program::StepKind::kStrategy:
      return link::settingsCommand({{"strategy", static_cast<double>(step.strategy)}}, step.blend);
    case program::StepKind::kDwell:
      return std::nullopt;
  }
  return std::nullopt;
}

/// Where a run of a program is: step `index()` of pass `pass()`, steps done so far.
class ProgramCursor {
 public:
  explicit ProgramCursor(const program::Program& program) : program_(&program) {}

  const program::Step& step() const { return program_->steps[static_cast<std::size_t>(index_)]; }
  int index() const { return index_; }  ///< 0-based, in its pass
  int pass() const { return pass_; }    ///< 1-based
  int done() const { return done_; }    ///< steps ended, over the passes
  int total() const { return static_cast<int>(program_->steps.size()) * program_->repeat; }
  bool finished() const { return done_ >= total(); }
  /// The current step ended: on to the next, the next pass's first after a pass's last. False
  /// once the program is done.
  bool advance() {
    ++done_;
    if (++index_ >= static_cast<int>(program_->steps.size())) {
      index_ = 0;
      ++pass_;
    }
    return !finished();
  }

 private:
  const program::Program* program_;
  int index_ = 0, pass_ = 1, done_ = 0;
};

/// Why the motion of a step did not end done, for people; empty if it did. `result` is its
/// link::MotionResult (kRunning: the client lost nacelle-rt, its record of the motion or its
/// slot before it ended), `status` the status that reported it.
inline std::string motionEndProblem(std::uint32_t result, const link::Status& status) {
  switch (result) {
    case link::MotionResult::kDone:
      return {};
    case link::MotionResult::kFaulted:
      return std::string("fault: ") + status.fault;
    case link::MotionResult::kStopped:
      return "the motion was stopped (" + std::string(link::stateName(status.state)) + ")";
    default:
      return "lost nacelle-rt, its record of the motion or this client's slot";
  }
}

/// Why a dwell cannot go on: it holds only while the robot stays enabled at rest. Empty while
/// it may.
inline std::string dwellProblem(const link::Status& status) {
  if (status.state == link::MachineState::kEnabled) return {};
  return "the robot left hold during the dwell (" + std::string(link::stateName(status.state)) +
         ")";
}

}  // namespace nacelle::common
