// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl identify: the robot's dynamic parameters through a running machine (standalone
// nacelle-rt or nacelle-hal in LinuxCNC's HAL). The excitation and the validation run are
// designed here from the robot config, checked by nacelle-rt's move check before they move,
// run by nacelle-rt in its cycle (kExcite) and recorded here from its telemetry at the full
// control rate; the solve and the files are nacelle-sim identify's (identification_pipeline).

#include "ctl/command.hpp"

namespace nacelle::ctl {

void addIdentifyCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
