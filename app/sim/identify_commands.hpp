// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim identify: ARCHI's dynamic parameters from an excitation run on virtual time.

#include <CLI/CLI.hpp>

namespace nacelle::sim {

/// Exit 0 identified, 2 bad input, 3 (ExitCode) when the run cannot identify, saying why.
void addIdentifyCommands(CLI::App& app);

}  // namespace nacelle::sim
