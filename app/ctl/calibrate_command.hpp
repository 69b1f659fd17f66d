// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl calibrate: ARCHI's self-calibration through a running machine (nacelle-rt or
// nacelle-hal): the designed poses visited by slow moves, the four drives read at rest at each,
// the drive offsets solved from the loop closure.

#include "ctl/command.hpp"

namespace nacelle::ctl {

void addCalibrateCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
