#pragma once

#include <filesystem>
#include <string>

namespace nacelle::config {

/// The folder of Nacelle's resources: $NACELLE_RESOURCE_DIR if set, else the source tree's.
std::filesystem::path resourceDir();

/// The shipped configuration of a robot ("archi" → resources/robots/archi.yaml).
std::filesystem::path defaultRobotConfig(const std::string& robot);

}  // namespace nacelle::config
