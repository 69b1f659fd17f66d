// SPDX-License-Identifier: GPL-3.0-or-later
#include "drive_backend.hpp"

namespace nacelle::rt_app {

bool chooseBackend(const std::string& option, config::DriveBackend configured,
                   config::DriveBackend& chosen, std::string& why) {
  if (option.empty()) {
    chosen = configured;
  } else if (option == "sim") {
    chosen = config::DriveBackend::kSimulated;
  } else if (option == "hal") {
    chosen = config::DriveBackend::kHal;
  } else {
    why = "--drives: expected sim or hal, got '" + option + "'";
    return false;
  }
  if (chosen == config::DriveBackend::kHal) {
    why = std::string(option.empty() ? "the robot configuration's hardware.backend is hal"
                                     : "--drives hal") +
          ": a real robot's drives are HAL pins, served by LinuxCNC's rtapi_app, which runs "
          "this machine itself: start it with nacelle-hal FILE.hal (README, \"Running a real "
          "robot\"), or simulate this robot with --drives sim";
    return false;
  }
  return true;
}

}  // namespace nacelle::rt_app
