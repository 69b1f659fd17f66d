// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "robots/archi/archi_types.hpp"

namespace nacelle::trajectory {

/// Where the nacelle should be now: pose (m, m, rad), velocity and acceleration.
struct CartesianSetpoint {
  archi::Pose pose = archi::Pose::Zero();
  archi::Pose velocity = archi::Pose::Zero();
  archi::Pose acceleration = archi::Pose::Zero();
};

}  // namespace nacelle::trajectory
