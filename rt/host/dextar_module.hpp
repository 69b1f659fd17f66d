// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's module for the RT floor's hosts (registered in robot_registry.cpp).

#include "host/robot_module.hpp"

namespace nacelle::host {

extern const RobotModule kDextarModule;

}  // namespace nacelle::host
