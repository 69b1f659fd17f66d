#pragma once

#include <filesystem>

#include "robots/archi/archi_model.hpp"

namespace nacelle::config {

/// The ARCHI model of a configuration file; throws ConfigError naming the key at fault.
archi::ArchiModel loadArchiModel(const std::filesystem::path& file);

}  // namespace nacelle::config
