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
  /// `hardware.homing`: absolute encoders need none; `reference-pose`: incremental encoders,
  /// homed by putting the robot at a known fixture pose and saying "home here". Until homed,
  /// the machine takes the robot to rest at `reference_pose` (x, y, θ; DexTAR x, y) and allows
  /// only slow drive-space jogs.
  bool reference_homing = false;  ///< the machine starts not homed (reference pose or switches)
  std::vector<double> reference_pose;
  /// `homing: switches` (DexTAR: each motor moves alone): each actuator searches for its home
  /// switch at `home_search_velocity` (its sign towards the switch), backs off slowly until it
  /// releases, and that reading is `home_switch_position`.
  bool switch_homing = false;
  std::vector<double> home_switch_position, home_search_velocity;
  /// `home_use_index`: after the switch releases, go on slowly to the encoder's index pulse
  /// (index-enable), and `home_switch_position` is where the index is: repeatable to a count
  /// where a switch is to a few hundredths of a degree.
  bool home_use_index = false;
  /// `home_final_move`: once homed, move to `reference_pose` (LinuxCNC's final move to HOME),
  /// at the commissioned jog speed; false: stay where the last latch left the robot.
  bool home_final_move = true;
};

/// The `hardware:` section for `count` drives whose positions are in `position_unit` (m, rad)
/// and commands in `command_unit` (N, N*m); every value checked like the rest of the file.
DriveSetup readDriveSetup(const ConfigDocument& doc, std::size_t count,
                          const std::string& position_unit, const std::string& command_unit,
                          bool switch_homing_possible);
/// The reference pose of `hardware.reference_pose` (`pose_unit`, e.g. "m, m, rad", with
/// `pose_count` numbers), or `otherwise` when absent.
std::vector<double> readReferencePose(const ConfigDocument& doc, const std::string& pose_unit,
                                      std::size_t pose_count, const std::vector<double>& otherwise);

}  // namespace nacelle::config
