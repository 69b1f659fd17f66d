// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Reads the {value, unit, source} entries of a robot configuration file and checks each one,
// shape and physical range, so every bad or missing value is reported with its file, line and
// key (through the one checked access, config/yaml_reader).

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "config/yaml_reader.hpp"

namespace nacelle::config {

class ConfigDocument {
 public:
  /// Parses `file` and checks its header: format "nacelle-robot", version 1, robot `robot`.
  ConfigDocument(const std::filesystem::path& file, const std::string& robot);

  /// The value at `key` ("section.name"), which must carry unit `unit` (or "deg" where `unit`
  /// is "rad", converted) and a source of "paper" or "assumed", and lie from `low` to `high`
  /// (in `unit`).
  double number(const std::string& key, const std::string& unit, double low, double high) const;
  std::vector<double> numbers(const std::string& key, const std::string& unit, std::size_t count,
                              double low, double high) const;
  /// A whole number from `low` to `high` (a count, a mode).
  int whole(const std::string& key, int low, int high) const;
  /// -1 or 1 (a side, an assembly mode), each of `count` numbers.
  std::vector<int> signs(const std::string& key, std::size_t count) const;

  /// Whether `key` ("section.name") is there: for the optional sections and values.
  bool has(const std::string& key) const;
  /// A plain word at `key` ("backend: hal"), one of `allowed`; `otherwise` when absent.
  std::string word(const std::string& key, const std::vector<std::string>& allowed,
                   const std::string& otherwise) const;

  /// Fails naming the first key of the mapping at `key` (when there) not in `allowed`: for the
  /// optional sections, where a misspelt key would silently leave its default.
  void onlyKeys(const std::string& key, const std::set<std::string>& allowed) const;

  /// Fails naming `key` and its line.
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  YamlField entry(const std::string& key, const std::string& unit, double& scale) const;
  YamlField field(const std::string& key) const;

  YamlFile file_;
};

}  // namespace nacelle::config
