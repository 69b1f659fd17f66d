// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/link_names.hpp"

namespace nacelle::link {

std::string_view stateName(MachineState state) {
  switch (state) {
    case MachineState::kDisabled:
      return "disabled";
    case MachineState::kEnabled:
      return "enabled";
    case MachineState::kMoving:
      return "moving";
    case MachineState::kStopping:
      return "stopping";
    case MachineState::kFault:
      return "fault";
    case MachineState::kEstop:
      return "e-stop";
  }
  return "unknown";
}

std::string_view motionName(MotionKind motion) {
  switch (motion) {
    case MotionKind::kNone:
      return "none";
    case MotionKind::kHold:
      return "hold";
    case MotionKind::kJog:
      return "jog";
    case MotionKind::kTrajectory:
      return "trajectory";
    case MotionKind::kStop:
      return "stop";
  }
  return "unknown";
}

std::string_view motionResultName(std::uint32_t result) {
  switch (result) {
    case MotionResult::kRunning:
      return "running";
    case MotionResult::kDone:
      return "done";
    case MotionResult::kStopped:
      return "stopped";
    case MotionResult::kFaulted:
      return "faulted";
    default:
      return "unknown";
  }
}

std::string_view reasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kUnknownCommand:
      return "unknown-command";
    case RejectReason::kNotFinite:
      return "not-finite";
    case RejectReason::kOutOfRange:
      return "out-of-range";
    case RejectReason::kBadState:
      return "bad-state";
    case RejectReason::kUnreachable:
      return "unreachable";
    case RejectReason::kLimit:
      return "limit";
    case RejectReason::kNotOwner:
      return "not-owner";
    case RejectReason::kUnsupported:
      return "unsupported";
    case RejectReason::kJogEnded:
      return "jog-ended";
  }
  return "unknown";
}

std::string estopSourceText(const Status& s) {
  switch (s.estop_source) {
    case EstopSource::kClientSlot:
      return "pid " + std::to_string(s.estop_pid) + " (client slot " +
             std::to_string(static_cast<int>(s.estop_slot) - 1) + ")";
    case EstopSource::kEstopWord:
      return "pid " + std::to_string(s.estop_pid) + " (e-stop word)";
    case EstopSource::kEstopChain:
      return "the e-stop chain (estop-ok)";
    case EstopSource::kSegmentTruncated:
      return "the segment's file, truncated by another process";
    case EstopSource::kNone:
      break;
  }
  return "nobody";
}

}  // namespace nacelle::link
