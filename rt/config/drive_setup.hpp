// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How Nacelle reaches a robot's drives, from the robot configuration's optional `hardware:`
// section: simulated by nacelle-rt (the default), or a real robot through LinuxCNC's HAL, with
// the calibration that turns the board's units into Nacelle's. The section is the same for
// both robots (ARCHI's `drives:` section describes the mechanism the controller models; this
// one describes how a lab's board reaches it).

#include <string_view>
#include <vector>

#include "config/config_value.hpp"

namespace nacelle::config {

enum class DriveBackend { kSimulated, kHal };

/// "sim" or "hal", as the configuration and --drives spell them.
std::string_view backendName(DriveBackend backend);

struct DriveSetup {
  DriveBackend backend = DriveBackend::kSimulated;
  /// Per drive (motor), the defaults of the HAL parameters nacelle.drive.N.position-scale,
  /// position-offset and command-scale (a setp in the .hal file overrides them).
  std::vector<double> position_scale, position_offset, command_scale;
  /// `hardware.commissioning`: the share of the force (torque) limit and of the jog speeds a
  /// newly wired robot starts with, until the operator leaves commissioning mode; 0: it starts
  /// out of it. The mode itself, when entered by hand, uses this share or 10 %.
  double commissioning = 0.0;
};

/// The `hardware:` section for `count` drives whose positions are in `position_unit` (m, rad)
/// and commands in `command_unit` (N, N*m); every value checked like the rest of the file.
DriveSetup readDriveSetup(const ConfigDocument& doc, std::size_t count,
                          const std::string& position_unit, const std::string& command_unit);

}  // namespace nacelle::config
