#pragma once
// Reads the {value, unit, source} entries of a robot configuration file and checks each one,
// so every bad or missing value is reported with its file and key.

#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"

namespace nacelle::config {

class ConfigDocument {
 public:
  /// Parses `file` and checks its header: format "nacelle-robot", version 1, robot `robot`.
  ConfigDocument(const std::filesystem::path& file, const std::string& robot);

  /// The value at `key` ("section.name"), which must carry unit `unit` (or "deg" where `unit`
  /// is "rad", converted) and a source of "paper" or "assumed".
  double number(const std::string& key, const std::string& unit) const;
  std::vector<double> numbers(const std::string& key, const std::string& unit,
                              std::size_t count) const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  /// The text at `node`; fails naming `key` and the line if it is not a scalar.
  std::string textOf(const YAML::Node& node, const std::string& key) const;

 private:
  YAML::Node entry(const std::string& key, const std::string& unit, double& scale) const;
  double scalar(const YAML::Node& node, const std::string& key, double scale) const;

  std::string file_;
  YAML::Node root_;
};

}  // namespace nacelle::config
