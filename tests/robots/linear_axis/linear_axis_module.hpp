// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The linear axis's module for the RT floor's hosts (rt/host/robot_module.hpp).

#include "host/robot_module.hpp"

namespace nacelle::linear_axis {

extern const host::RobotModule kLinearAxisModule;

}  // namespace nacelle::linear_axis
