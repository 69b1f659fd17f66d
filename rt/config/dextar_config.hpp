// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>

#include "config/config_value.hpp"
#include "config/drive_setup.hpp"

#include "control/five_bar_controller.hpp"
#include "plant/five_bar_plant.hpp"
#include "plant/simulated_homing.hpp"
#include "robots/five_bar/five_bar_model.hpp"

namespace nacelle::config {

/// Everything resources/robots/dextar.yaml describes.
struct DextarConfig {
  DriveSetup hardware;  ///< how the drives are reached (hardware: section)
  five_bar::FiveBarModel model;
  control::FiveBarControlSettings control;  ///< carries the identified model
  plant::FiveBarPlantParameters plant;      ///< the model × (1 + mismatch), or simulation.plant:
  double mismatch = 0.0;
  /// k_eff of the stiffness budget (loop_stiffness.*), N/m; the plant's when compliant_loop.
  double loop_stiffness = 0.0;
  double budget_loop_stiffness = 0.0;  ///< as the file has it, before any scaling
  bool compliant_loop = false;
  /// The simulated motors' home switches, index marks and encoder power-up readings
  /// (simulation.home_switch_at, index_at, encoder_shift; each optional).
  plant::SimulatedHoming simulated_homing;
};

/// The series terms of the stiffness budget, in the file's order.
inline constexpr const char* kLoopStiffnessTerms[] = {
    "distal_link_axial",     "elbow_joint",         "platform_joint",
    "proximal_link_bending", "motor_shaft_torsion", "motor_support"};

/// Throws ConfigError naming the key at fault.
DextarConfig loadDextarConfig(const std::filesystem::path& file);
/// The same of a document already parsed, under its overrides (a study's sweep point).
DextarConfig readDextarConfig(const ConfigDocument& doc);

/// The geometry part of loadDextarConfig().
five_bar::FiveBarModel loadFiveBarModel(const std::filesystem::path& file);

}  // namespace nacelle::config
