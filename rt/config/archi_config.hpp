// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>

#include "config/config_value.hpp"
#include "config/drive_setup.hpp"

#include "control/archi_controller.hpp"
#include "plant/archi_plant.hpp"
#include "robots/archi/archi_model.hpp"

namespace nacelle::config {

/// Everything resources/robots/archi.yaml describes.
struct ArchiConfig {
  DriveSetup hardware;      ///< how the drives are reached (hardware: section)
  archi::ArchiModel model;  ///< the controller's (nominal) model
  control::ArchiControlSettings control;
  plant::ArchiPlantSettings plant;  ///< how the simulated robot differs from the model
};

/// Throws ConfigError naming the key at fault.
ArchiConfig loadArchiConfig(const std::filesystem::path& file);
/// The same of a document already parsed, under its overrides (a study's sweep point).
ArchiConfig readArchiConfig(const ConfigDocument& doc);

/// The model part of loadArchiConfig().
archi::ArchiModel loadArchiModel(const std::filesystem::path& file);

}  // namespace nacelle::config
