// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim's trajectory programs: `check program FILE` (the preview: the whole path checked
// and every strategy's predicted drive forces, nothing simulated) and `run program FILE` (the
// same, then the program run on the simulated robot, measured beside predicted).

#include <CLI/CLI.hpp>

namespace nacelle::sim {

/// Adds `check program`, and `program` to the `run` command addRunCommands made.
void addProgramCommands(CLI::App& app);

}  // namespace nacelle::sim
