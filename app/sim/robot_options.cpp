// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/robot_options.hpp"

#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "sim/number_list.hpp"

namespace nacelle::sim {

void addRobotOptions(CLI::App& command, RobotOptions& options) {
  command.add_option("--robot", options.robot, "Robot to model (archi; some commands dextar)")
      ->default_val("archi");
  command.add_option("--config", options.config,
                     "Robot configuration file (default: resources/robots/<robot>.yaml)");
}

config::ArchiConfig loadArchi(const RobotOptions& options) {
  if (options.robot != "archi")
    throw UsageError("--robot: unknown robot '" + options.robot + "' (this command knows: archi)");
  const auto file = options.config.empty() ? config::defaultRobotConfig(options.robot)
                                           : std::filesystem::path(options.config);
  try {
    return config::loadArchiConfig(file);
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("robot configuration: ") + e.what());
  }
}

config::DextarConfig loadDextarRobot(const RobotOptions& options) {
  const auto file = options.config.empty() ? config::defaultRobotConfig("dextar")
                                           : std::filesystem::path(options.config);
  try {
    return config::loadDextarConfig(file);
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("robot configuration: ") + e.what());
  }
}

}  // namespace nacelle::sim
