// SPDX-License-Identifier: GPL-3.0-or-later
#include "linear_axis_config.hpp"

#include <vector>

#include "config/config_value.hpp"
#include "config/control_loop_keys.hpp"

namespace nacelle::linear_axis {

LinearAxisConfig loadLinearAxisConfig(const std::filesystem::path& file) {
  const config::ConfigDocument doc(file, "linear-axis");
  LinearAxisConfig c;
  c.mass = doc.number("axis.mass", "kg", 0.01, 1000.0);
  c.friction = doc.number("axis.friction", "N*s/m", 0.0, 1e4);
  const std::vector<double> stroke = doc.numbers("axis.stroke", "m", 2, -10.0, 10.0);
  if (!(stroke[0] < 0.0 && stroke[1] > 0.0))
    doc.fail("axis.stroke", "must hold 0 m, where the simulated carriage starts");
  c.stroke_min = stroke[0];
  c.stroke_max = stroke[1];
  c.max_force = doc.number("axis.max_force", "N", 0.1, 1e5);
  c.max_speed = doc.number("axis.max_speed", "m/s", 0.001, 10.0);
  const config::ControlLoopKeys loop = config::readControlLoopKeys(doc, 1.0, 50.0);
  c.rate = loop.rate;
  c.natural_frequency = loop.natural_frequency;
  c.damping_ratio = loop.damping_ratio;
  c.plant_mass = doc.number("simulation.mass", "kg", 0.01, 1000.0);
  c.plant_friction = doc.number("simulation.friction", "N*s/m", 0.0, 1e4);
  c.hardware = config::readDriveSetup(doc, 1, "m", "N", false);
  return c;
}

}  // namespace nacelle::linear_axis
