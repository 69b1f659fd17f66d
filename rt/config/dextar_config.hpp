#pragma once

#include <filesystem>

#include "robots/five_bar/five_bar_model.hpp"

namespace nacelle::config {

/// The five-bar model of resources/robots/dextar.yaml; throws ConfigError naming the key.
five_bar::FiveBarModel loadFiveBarModel(const std::filesystem::path& file);

}  // namespace nacelle::config
