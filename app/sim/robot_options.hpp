// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The --robot and --config options every nacelle-sim command shares.

#include <string>

#include <CLI/CLI.hpp>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"

namespace nacelle::sim {

struct RobotOptions {
  std::string robot = "archi";
  std::string config;  // empty: the shipped resources/robots/<robot>.yaml
};

void addRobotOptions(CLI::App& command, RobotOptions& options);

/// The ARCHI configuration the options name, or a UsageError saying what is wrong with it.
config::ArchiConfig loadArchi(const RobotOptions& options);
/// The DexTAR configuration the options name (--robot dextar).
config::DextarConfig loadDextarRobot(const RobotOptions& options);

}  // namespace nacelle::sim
