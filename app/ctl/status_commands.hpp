// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl status and watch: read nacelle-rt's status block and telemetry. Readers take no
// client slot, so they work with every slot taken.

#include "ctl/command.hpp"

namespace nacelle::ctl {

/// `status`: state, fault, strategy and timing.
void addStatusCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

/// `watch`: telemetry for a while, and whether every sample came.
void addWatchCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
