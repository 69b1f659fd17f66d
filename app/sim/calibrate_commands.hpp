// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim calibrate: ARCHI's self-calibration on virtual time — design the poses, move the
// simulated robot through them, record the encoders at rest, solve for the drive offsets.

#include <CLI/CLI.hpp>

namespace nacelle::sim {

/// Exit 0 when solved, 2 on bad input, 3 when the recordings cannot calibrate (with the reason).
void addCalibrateCommands(CLI::App& app);

}  // namespace nacelle::sim
