// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one place nacelle-rt chooses its drives: the robot configuration's hardware.backend, or
// --drives on the command line. nacelle-rt's own loop can host only the simulated drives; a real
// robot's drives are HAL pins, and HAL's pins are served by LinuxCNC's rtapi_app, which hosts the
// same machine as the `nacelle` component (nacelle-hal FILE.hal).

#include <string>

#include "config/drive_setup.hpp"

namespace nacelle::rt_app {

/// --drives' value ("" none given) over the configuration's: the backend to run, or the reason
/// it cannot run in nacelle-rt in `why` (and false).
bool chooseBackend(const std::string& option, config::DriveBackend configured,
                   config::DriveBackend& chosen, std::string& why);

}  // namespace nacelle::rt_app
