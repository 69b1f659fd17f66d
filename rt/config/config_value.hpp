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

/// A value that stands in for a configuration's own (a study's sweep point): `key` as the
/// loader reads it ("control.natural_frequency"), `index` 0 for the whole entry (a list's every
/// element) or the 1-based element of a list, the value in `unit`, which must be the entry's
/// (or deg for rad). `origin` says where it came from in messages ("study.yaml:14:
/// sweep.parameters.control.natural_frequency").
struct ConfigOverride {
  std::string key;
  std::size_t index = 0;
  double value = 0.0;
  std::string unit;
  std::string origin;
};

class ConfigDocument {
 public:
  /// Parses `file` and checks its header: format "nacelle-robot", version 1, robot `robot`.
  ConfigDocument(const std::filesystem::path& file, const std::string& robot);
  /// The same of a text already read; `name` stands for the file in messages.
  ConfigDocument(std::string name, const std::string& text, const std::string& robot);

  /// Values the loader reads instead of the file's, checked as the file's are (unit, range and
  /// every rule across keys); a key the file lacks counts as given. Replaces earlier ones.
  void setOverrides(std::vector<ConfigOverride> overrides);
  /// Fails naming the first override no read asked for: a misspelt key, or one this robot's
  /// configuration does not read (a loader calls it last).
  void checkOverridesUsed() const;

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
  /// The override of `key`'s element `index` (0: the whole entry), marked used; null if none.
  const ConfigOverride* overrideOf(const std::string& key, std::size_t index) const;
  bool overridden(const std::string& key) const;
  /// The override's value checked against `unit` and the range, converted to `unit`.
  double overrideValue(const ConfigOverride& o, const std::string& unit, double low,
                       double high) const;
  std::vector<double> overriddenNumbers(const std::string& key, const std::string& unit,
                                        std::size_t count, double low, double high) const;
  /// The `count` numbers of an entry's value, each in range (`scale` from its unit).
  std::vector<double> listOf(const YamlField& value, double scale, const std::string& unit,
                             std::size_t count, double low, double high) const;
  [[noreturn]] void failOverride(const ConfigOverride& o, const std::string& problem) const;

  YamlFile file_;
  std::vector<ConfigOverride> overrides_;
  mutable std::vector<bool> used_;
};

}  // namespace nacelle::config
