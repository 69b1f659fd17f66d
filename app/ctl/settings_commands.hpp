// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl strategy, preload, eta, blend and set: the controller's settings by name, each
// change one command through a client slot.

#include "ctl/command.hpp"

namespace nacelle::ctl {

/// ARCHI's: strategy and preload, in that order.
void addArchiSettingCommands(CLI::App& app, const GlobalOptions& global, Commands& commands);

/// DexTAR's: eta and blend, in that order.
void addDextarSettingCommands(CLI::App& app, const GlobalOptions& global, Commands& commands);

/// Any robot's: set NAME=VALUE..., by its setting channels' names.
void addSetCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
