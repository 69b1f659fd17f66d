// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Link commands as the tests write them.

#include "link/link_layout.hpp"

namespace nacelle::testing {

inline link::Command command(link::CommandType type) {
  link::Command c{};
  c.type = type;
  return c;
}

/// Move-to (x, y, θ) in `duration` s; profile 0 sine-ramp, 1 cycloidal, 2 quintic.
inline link::Command moveTo(double x, double y, double theta, double duration, int profile = 0) {
  link::Command c = command(link::CommandType::kMoveTo);
  c.pose[0] = x;
  c.pose[1] = y;
  c.pose[2] = theta;
  c.duration = duration;
  c.profile = profile;
  return c;
}

/// A continuous jog of `axis` at `velocity`; `refresh`: a refresh of a running jog (the
/// dead-man's), never a start.
inline link::Command jog(int axis, double velocity, bool refresh) {
  link::Command c = command(link::CommandType::kJog);
  c.axis = axis;
  c.velocity = velocity;
  c.flags = refresh ? link::kJogContinue : 0;
  return c;
}

}  // namespace nacelle::testing
