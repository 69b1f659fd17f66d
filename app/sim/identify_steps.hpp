// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim identify's steps apart, so that a recording made anywhere (nacelle-ctl identify's
// excitation.csv from a lab's robot, a run on virtual time) can be solved and checked here:
//   identify excite   --out DIR                 both runs designed: excitation.json,
//   validation.json identify run      --excitation F --out CSV  run on the simulated plant,
//   recorded as a machine does identify solve    --excitation-run CSV --validation-run CSV --out
//   DIR identify validate --identified YAML --recording CSV
// Exit 0 done, 2 bad input, 3 when it cannot identify (the reason said).

#include <CLI/CLI.hpp>

namespace nacelle::sim {

void addIdentifySteps(CLI::App& identify);

}  // namespace nacelle::sim
