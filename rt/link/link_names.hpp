// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Names of the link's enumerations, for logs, JSON and messages. Literals: usable anywhere,
// the RT thread included (each is a null-terminated string).

#include <string_view>

#include "link/link_layout.hpp"

namespace nacelle::link {

std::string_view stateName(MachineState state);
std::string_view motionName(MotionKind motion);
std::string_view reasonName(RejectReason reason);

}  // namespace nacelle::link
