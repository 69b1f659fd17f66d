// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim run ...: experiments of the simulated robots on virtual time.

#include <CLI/CLI.hpp>

namespace nacelle::sim {

void addRunCommands(CLI::App& app);

}  // namespace nacelle::sim
