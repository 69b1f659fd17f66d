// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The ARCHI commands of nacelle-sim: kinematics, forward, distribute.

#include <CLI/CLI.hpp>

namespace nacelle::sim {

void addArchiCommands(CLI::App& app);

}  // namespace nacelle::sim
