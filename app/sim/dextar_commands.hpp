// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim's DexTAR experiments: `run dextar-crossing` and `run dextar-crossing-map`.

#include <CLI/CLI.hpp>

namespace nacelle::sim {

/// Adds the DexTAR experiments under the `run` subcommand.
void addDextarRunCommands(CLI::App& run);

}  // namespace nacelle::sim
