// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The linear axis's configuration file (linear_axis.yaml), read through Nacelle's checked
// reader: every bad value is refused naming its file, line and key.

#include <filesystem>

#include "config/drive_setup.hpp"

namespace nacelle::linear_axis {

struct LinearAxisConfig {
  config::DriveSetup hardware;
  double mass = 2.0;                           ///< kg, the controller's model
  double friction = 4.0;                       ///< N·s/m, viscous
  double stroke_min = -0.2, stroke_max = 0.2;  ///< m
  double max_force = 60.0;                     ///< N
  double max_speed = 0.5;                      ///< m/s
  double rate = 1000.0;                        ///< Hz
  double natural_frequency = 15.0;             ///< Hz
  double damping_ratio = 1.0;
  double plant_mass = 2.2;      ///< kg, the simulation's truth
  double plant_friction = 5.0;  ///< N·s/m
};

LinearAxisConfig loadLinearAxisConfig(const std::filesystem::path& file);

}  // namespace nacelle::linear_axis
