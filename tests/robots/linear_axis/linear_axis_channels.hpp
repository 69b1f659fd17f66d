// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The linear axis's telemetry channels (rt/telemetry/telemetry_channels.hpp): a new one is a line.

#include "link/link_layout.hpp"

namespace nacelle::linear_axis {

struct AxisSample {
  double position = 0.0, velocity = 0.0, desired = 0.0, error = 0.0, force = 0.0;
  double force_limit = 0.0;  ///< N, a setting: the force the controller may command
  double jog_speed = 0.0;    ///< m/s: the top jog speed, x its one jog axis
};

template <class Sink>
void linearAxisChannels(Sink& c, const AxisSample& s) {
  using K = link::ChannelKind;
  c("position", "m", K::kMeasured, s.position);
  c("velocity", "m/s", K::kMeasured, s.velocity);
  c("desired_position", "m", K::kDesired, s.desired);
  c("error", "m", K::kEstimated, s.error);
  c("force", "N", K::kCommanded, s.force);
  c("force_limit", "N", K::kSetting, s.force_limit);
  c("jog_x", "m/s", K::kJogSpeed, s.jog_speed);
}

}  // namespace nacelle::linear_axis
