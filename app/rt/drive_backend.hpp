// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one place nacelle-rt chooses its drives: the robot configuration's hardware.backend, or
// --drives on the command line. nacelle-rt's own loop can host only the simulated drives; a real
// robot's drives are HAL pins, and HAL's pins are served by LinuxCNC's rtapi_app, which hosts the
// same machine as the `nacelle` component (nacelle-hal FILE.hal).

#include <memory>
#include <string>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "drives/drive_interface.hpp"
#include "drives/motor_interface.hpp"

namespace nacelle::rt_app {

/// --drives' value ("" none given) over the configuration's: the backend to run, or the reason
/// it cannot run in nacelle-rt in `why` (and false).
bool chooseBackend(const std::string& option, config::DriveBackend configured,
                   config::DriveBackend& chosen, std::string& why);

/// The drives of `backend` (the simulated robot starts at `home`); null if nacelle-rt cannot
/// host that backend.
std::unique_ptr<drives::DriveInterface> makeArchiDrives(config::DriveBackend backend,
                                                        const config::ArchiConfig& config,
                                                        double period, const archi::Pose& home);
std::unique_ptr<drives::MotorInterface> makeDextarMotors(config::DriveBackend backend,
                                                         const config::DextarConfig& config,
                                                         double period,
                                                         const five_bar::Point& home);

}  // namespace nacelle::rt_app
