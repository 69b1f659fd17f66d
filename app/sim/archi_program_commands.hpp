// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's `check program` (every strategy's predicted drive forces along the whole path) and
// `run program` (the moves run on the simulated robot per strategy, measured beside predicted).

#include "sim/program_options.hpp"

namespace nacelle::sim {

/// Exit 3 (ExitCode) when the program is refused.
void checkArchiProgram(const ProgramOptions& o);
void runArchiProgram(const ProgramOptions& o);

}  // namespace nacelle::sim
