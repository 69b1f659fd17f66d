// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one checked access to the YAML files Nacelle reads (robot configurations, programs).
// yaml-cpp throws its own exceptions for a value of the wrong shape ("bad conversion", a
// subscript of a scalar, ...); nothing here lets one out: every read checks the node's shape
// first and every refusal is a ConfigError "FILE:LINE: KEY.PATH: problem", so a user can find
// what to fix and a program can say it and exit 2.

#include <cstddef>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"

namespace nacelle::config {

class YamlField;

/// One parsed YAML document. Refused on load, with the line: a syntax error, more than one
/// document, a key given twice (yaml-cpp would silently keep the first), a key that is not a
/// word, and aliases (*name), which let a document refer to itself or expand exponentially.
class YamlFile {
 public:
  /// `name` stands for the file in messages; `separator` joins a map's path to its keys
  /// ("masses.nacelle_mass" for robot configs, "step 2 (move): pose" for programs).
  YamlFile(std::string name, const std::string& text, std::string separator = ".");

  YamlField root() const;
  const std::string& name() const { return name_; }
  const std::string& separator() const { return separator_; }

  /// Throws "NAME:LINE: PATH: problem" (line 0 and an empty path are left out).
  [[noreturn]] void fail(int line, const std::string& path, const std::string& problem) const;

 private:
  std::string name_;
  std::string separator_;
  YAML::Node root_;
};

/// A node of a YamlFile with its key path and line; possibly absent (a key the file lacks).
class YamlField {
 public:
  YamlField(const YamlFile& file, YAML::Node node, std::string path, int line);

  bool present() const;  ///< there, and not null ("key:" or "key: ~")
  bool isMap() const { return present() && node_.IsMap(); }
  bool isList() const { return present() && node_.IsSequence(); }
  bool isScalar() const { return present() && node_.IsScalar(); }
  /// "a mapping", "a list", "a text", "nothing": for messages.
  std::string shape() const;
  const std::string& path() const { return path_; }
  int line() const { return line_; }

  /// The same node under another path in messages.
  YamlField named(std::string path) const;
  /// The value at `key` (possibly absent); this must be a mapping.
  YamlField at(const std::string& key) const;
  /// The `index`th item; this must be a list of more than `index` items.
  YamlField at(std::size_t index) const;
  /// A list's or a mapping's number of items (0 for anything else).
  std::size_t size() const;
  /// A mapping's entries in the file's order; this must be a mapping.
  std::vector<std::pair<std::string, YamlField>> entries() const;
  /// Fails naming the first key of this mapping not in `allowed`.
  void onlyKeys(const std::set<std::string>& allowed) const;

  /// A scalar's text; fails if missing, a mapping or a list.
  std::string text() const;
  /// A finite number; fails naming the text if it is none (".nan", "abc", "1e999", a list).
  double number() const;
  /// A finite number from `low` to `high` (`unit` for the message, "" for none).
  double number(double low, double high, const std::string& unit) const;

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  const YamlFile* file_;
  YAML::Node node_;
  std::string path_;
  int line_;
};

/// `text` in quotes for a message, cut to a readable length: a file may hold a 1 MiB scalar.
std::string inQuotes(const std::string& text);
/// The same without the quotes (a number as the file spells it).
std::string shortened(const std::string& text);

/// `text` with what is not printable UTF-8 written as \xNN: messages end up in terminals and
/// in JSON, which a stray byte from a damaged file must not garble or break.
std::string printable(const std::string& text);

/// "0.5 to 2 Hz": how a range reads in messages.
std::string describeRange(double low, double high, const std::string& unit);

}  // namespace nacelle::config
