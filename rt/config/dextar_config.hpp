#pragma once

#include <filesystem>

#include "control/five_bar_controller.hpp"
#include "plant/five_bar_plant.hpp"
#include "robots/five_bar/five_bar_model.hpp"

namespace nacelle::config {

/// Everything resources/robots/dextar.yaml describes.
struct DextarConfig {
  five_bar::FiveBarModel model;
  control::FiveBarControlSettings control;  ///< carries the identified model
  plant::FiveBarPlantParameters plant;      ///< the identified model with the mismatch applied
  double mismatch = 0.0;
};

/// Throws ConfigError naming the key at fault.
DextarConfig loadDextarConfig(const std::filesystem::path& file);

/// The geometry part of loadDextarConfig().
five_bar::FiveBarModel loadFiveBarModel(const std::filesystem::path& file);

}  // namespace nacelle::config
