// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Names of the link's enumerations, for logs, JSON and messages. Literals: usable anywhere,
// the RT thread included (each is a null-terminated string).

#include <string>
#include <string_view>

#include "link/link_layout.hpp"

namespace nacelle::link {

std::string_view stateName(MachineState state);
std::string_view motionName(MotionKind motion);
std::string_view reasonName(RejectReason reason);
/// "running", "done", "stopped", "faulted" (a MotionResult), "unknown" for anything else.
std::string_view motionResultName(std::uint32_t result);
/// Who or what pressed the latched e-stop of `s`: "pid 4711 (client slot 2)", "the e-stop
/// chain (estop-ok)". Not for the RT thread (it allocates).
std::string estopSourceText(const Status& s);

}  // namespace nacelle::link
