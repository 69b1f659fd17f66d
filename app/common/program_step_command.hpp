// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a program's step asks of nacelle-rt, one mapping for every client that runs programs
// (the console's runner and nacelle-ctl program; each wrote it once).

#include <optional>

#include "link/link_layout.hpp"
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
      c.type = link::CommandType::kRunPreset;
      c.preset = static_cast<int>(link::Preset::kDextarCrossing);
      return c;
    case program::StepKind::kStrategy:
      c.type = link::CommandType::kSetStrategy;
      c.strategy = static_cast<std::int32_t>(step.strategy);
      c.blend_time = step.blend;
      return c;
    case program::StepKind::kDwell:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace nacelle::common
