// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot config whose simulated robot has a truth of its own: the shipped config with a
// `simulation.plant:` section, for the identification tests (each uses its own truth).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace nacelle::testing {

/// resources/robots/ROBOT.yaml under `source_dir`, with `plant` (the lines of a `  plant:`
/// section) under its `simulation:` line, written to `file`; false if it has no such line.
inline bool writeConfigWithPlant(const std::filesystem::path& source_dir, const std::string& robot,
                                 const std::string& plant, const std::filesystem::path& file) {
  std::ifstream in(source_dir / "resources" / "robots" / (robot + ".yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string section = "\nsimulation:\n";
  const std::size_t at = yaml.find(section);
  if (at == std::string::npos) return false;
  yaml.insert(at + section.size(), plant);
  std::ofstream(file) << yaml;
  return true;
}

}  // namespace nacelle::testing
