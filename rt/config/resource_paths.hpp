// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>

namespace nacelle::config {

/// The folder of Nacelle's resources: $NACELLE_RESOURCE_DIR if set; else, installed,
/// <prefix>/share/nacelle beside the program's <prefix>/bin; else (a build tree) the source
/// tree's resources.
std::filesystem::path resourceDir();

/// The shipped configuration of a robot ("archi" → resources/robots/archi.yaml).
std::filesystem::path defaultRobotConfig(const std::string& robot);

}  // namespace nacelle::config
