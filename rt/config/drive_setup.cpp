// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/drive_setup.hpp"

#include <cmath>

namespace nacelle::config {

std::string_view backendName(DriveBackend backend) {
  return backend == DriveBackend::kHal ? "hal" : "sim";
}

DriveSetup readDriveSetup(const ConfigDocument& doc, std::size_t count,
                          const std::string& position_unit, const std::string& command_unit) {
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

}  // namespace nacelle::config
