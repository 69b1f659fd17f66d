// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "robots/planar_pose.hpp"

namespace nacelle::trajectory {

/// Where the robot should be now: pose (m, m, rad), velocity and acceleration.
struct CartesianSetpoint {
  planar::Pose pose = planar::Pose::Zero();
  planar::Pose velocity = planar::Pose::Zero();
  planar::Pose acceleration = planar::Pose::Zero();
};

}  // namespace nacelle::trajectory
