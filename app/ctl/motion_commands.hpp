// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl move, preset and jog: motions through a client slot, heartbeated until they end
// (the slot's watchdog stops a motion whose client stopped beating).

#include "ctl/command.hpp"

namespace nacelle::ctl {

/// Adds move, preset and jog, in that order (the order --help lists).
void addMotionCommands(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
