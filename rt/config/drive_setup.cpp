// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/drive_setup.hpp"

#include <cmath>

namespace nacelle::config {

std::string_view backendName(DriveBackend backend) {
  return backend == DriveBackend::kHal ? "hal" : "sim";
}

DriveSetup readDriveSetup(const ConfigDocument& doc, std::size_t count,
                          const std::string& position_unit, const std::string& command_unit,
                          bool switch_homing_possible) {
  DriveSetup setup;
  setup.backend = doc.word("hardware.backend", {"sim", "hal"}, "sim") == "hal"
                      ? DriveBackend::kHal
                      : DriveBackend::kSimulated;
  // Board units are whatever the lab's HAL driver gives (counts, turns, volts): wide ranges,
  // but never 0 or a scale that would turn 1 unit into kilometres.
  const auto values = [&](const char* key, const std::string& unit, double low, double high,
                          double otherwise) {
    const std::string k = std::string("hardware.") + key;
    return doc.has(k) ? doc.numbers(k, unit, count, low, high)
                      : std::vector<double>(count, otherwise);
  };
  setup.position_scale = values("position_scale", position_unit + "/unit", -1e3, 1e3, 1.0);
  setup.position_offset = values("position_offset", position_unit, -1e3, 1e3, 0.0);
  setup.command_scale = values("command_scale", "unit/" + command_unit, -1e3, 1e3, 1.0);
  const std::string homing =
      doc.word("hardware.homing", {"absolute", "reference-pose", "switches"}, "absolute");
  // Each actuator must move alone to find its switch: DexTAR's motors can, ARCHI's carriages
  // (four drives on a three-dof chain) cannot.
  if (homing == "switches" && !switch_homing_possible)
    doc.fail("hardware.homing",
             "switches: one carriage cannot move alone in this closed chain; use reference-pose "
             "(the robot at a fixture, then 'home here') or absolute encoders");
  setup.reference_homing = homing == "reference-pose" || homing == "switches";
  setup.switch_homing = homing == "switches";
  if (setup.switch_homing) {
    if (!doc.has("hardware.home_switch_position") || !doc.has("hardware.home_search_velocity"))
      doc.fail("hardware.homing",
               "switches needs hardware.home_switch_position (where each switch releases) and "
               "hardware.home_search_velocity (towards it)");
    setup.home_switch_position =
        doc.numbers("hardware.home_switch_position", position_unit, count, -10.0, 10.0);
    setup.home_search_velocity =
        doc.numbers("hardware.home_search_velocity", position_unit + "/s", count, -2.0, 2.0);
    for (std::size_t i = 0; i < count; ++i)
      if (setup.home_search_velocity[i] == 0.0)
        doc.fail("hardware.home_search_velocity",
                 std::to_string(i + 1) + ": 0 never reaches the switch");
    setup.home_use_index =
        doc.word("hardware.home_use_index", {"false", "true"}, "false") == "true";
    setup.home_final_move =
        doc.word("hardware.home_final_move", {"false", "true"}, "true") == "true";
  } else {
    for (const char* key : {"hardware.home_use_index", "hardware.home_final_move"})
      if (doc.has(key)) doc.fail(key, "applies to hardware.homing: switches only");
  }
  setup.commissioning =
      doc.has("hardware.commissioning") ? doc.number("hardware.commissioning", "1", 0.0, 1.0) : 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (std::abs(setup.position_scale[i]) < 1e-12)
      doc.fail("hardware.position_scale", "drive " + std::to_string(i + 1) + "'s scale is 0");
    if (std::abs(setup.command_scale[i]) < 1e-12)
      doc.fail("hardware.command_scale", "drive " + std::to_string(i + 1) + "'s scale is 0");
  }
  return setup;
}

std::vector<double> readReferencePose(const ConfigDocument& doc, const std::string& pose_unit,
                                      std::size_t pose_count,
                                      const std::vector<double>& otherwise) {
  if (!doc.has("hardware.reference_pose")) return otherwise;
  return doc.numbers("hardware.reference_pose", pose_unit, pose_count, -10.0, 10.0);
}

}  // namespace nacelle::config
