// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the status block can hold when nacelle-rt wrote it. The block is rewritten every cycle,
// so a value outside this is a scribble of the segment by another process (lasting until the
// next cycle), never a count or a state to show an operator.

#include <cmath>

#include "link/link_layout.hpp"

namespace nacelle::link {

/// nullptr if `s` could have come from nacelle-rt, else the first thing that could not.
inline const char* statusImplausibility(const Status& s) {
  if (static_cast<std::uint32_t>(s.state) > static_cast<std::uint32_t>(MachineState::kEstop))
    return "no such machine state";
  if (static_cast<std::uint32_t>(s.motion) > static_cast<std::uint32_t>(MotionKind::kStop))
    return "no such motion kind";
  if (s.motion_owner < -1 || s.motion_owner >= static_cast<std::int32_t>(kClientSlots))
    return "motion owner is not a client slot";
  if (s.last_motion_result > MotionResult::kFaulted) return "no such motion result";
  // (Overruns count missed periods, and may exceed the cycles run: an RT stopped for 2 s.)
  if (s.motions_completed > s.cycle) return "more motions completed than cycles";
  if (static_cast<std::uint32_t>(s.experiment.state) >
      static_cast<std::uint32_t>(ExperimentState::kFailed))
    return "no such experiment state";
  if (s.experiment.steps_done > s.experiment.steps) return "more experiment runs done than it has";
  if (s.estop_slot > kClientSlots) return "e-stop slot is not a client slot";
  if (static_cast<std::uint32_t>(s.estop_source) >
      static_cast<std::uint32_t>(EstopSource::kSegmentTruncated))
    return "no such e-stop source";
  if (s.rt_heartbeat_ns < 0) return "its last cycle is before the clock's start";
  if (s.recovery > 1) return "limit recovery flag is not 0 or 1";
  if (s.homed > 1) return "homed flag is not 0 or 1";
  if (!(s.commissioning >= 0.0 && s.commissioning <= 1.0))
    return "commissioning share is not in [0, 1]";
  if (!std::isfinite(s.time) || s.time < 0.0) return "time is not a time";
  if (!std::isfinite(s.lag_ms)) return "lag is not a number";
  return nullptr;
}

}  // namespace nacelle::link
