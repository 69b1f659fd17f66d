// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's `check program` (the path and torques predicted from P0 or --from, in assembly mode
// +1, with nacelle-rt's limits) and `run program` (on the simulated five-bar, measured beside
// predicted).

#include "sim/program_options.hpp"

namespace nacelle::sim {

/// Exit 3 (ExitCode) when the program is refused; `run` exits 1 when it did not complete.
void checkDextarProgram(const ProgramOptions& o);
void runDextarProgram(const ProgramOptions& o);

}  // namespace nacelle::sim
