// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl enable, disable, estop, reset and abort: the machine's state, not its motion.
// The e-stop and disable go through the segment header's words and need no client slot, so
// they work when every slot is held (by frozen processes, say).

#include "ctl/command.hpp"

namespace nacelle::ctl {

/// Adds enable, disable, estop, reset and abort, in that order (the order --help lists).
void addMachineCommands(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
