#include "config/config_value.hpp"

#include <cmath>
#include <numbers>

#include "config/text_file.hpp"

namespace nacelle::config {

ConfigDocument::ConfigDocument(const std::filesystem::path& file, const std::string& robot)
    : file_(file.string()) {
  const std::string text = readTextFile(file, "robot configuration");
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_ + ": not valid YAML: " + e.what());
  }
  if (!root_.IsMap()) throw ConfigError(file_ + ": expected a mapping at the top level");
  const auto header = [&](const char* key) {
    const YAML::Node node = root_[key];
    if (!node) fail(key, "missing");
    return textOf(node, key);
  };
  if (header("format") != "nacelle-robot")
    fail("format", "expected 'nacelle-robot', got '" + header("format") + "'");
  if (header("version") != "1")
    fail("version", "this Nacelle reads version 1, the file is version " + header("version"));
  if (header("robot") != robot)
    fail("robot", "expected '" + robot + "', got '" + header("robot") + "'");
}

void ConfigDocument::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(file_ + ": " + key + ": " + problem);
}

std::string ConfigDocument::textOf(const YAML::Node& node, const std::string& key) const {
  // A map or a list where a text belongs: named with its line, never yaml-cpp's "bad
  // conversion" escaping to main.
  if (!node.IsScalar())
    fail(key, "expected a text at line " + std::to_string(node.Mark().line + 1) + ", got a " +
                  (node.IsMap()        ? "mapping"
                   : node.IsSequence() ? "list"
                                       : "null"));
  return node.Scalar();
}

YAML::Node ConfigDocument::entry(const std::string& key, const std::string& unit,
                                 double& scale) const {
  const std::size_t dot = key.find('.');
  const YAML::Node section = root_[key.substr(0, dot)];
  if (!section || !section.IsMap()) fail(key, "missing (no section '" + key.substr(0, dot) + "')");
  const YAML::Node node = section[key.substr(dot + 1)];
  if (!node) fail(key, "missing");
  if (!node.IsMap() || !node["value"])
    fail(key, "expected {value: ..., unit: " + unit + ", source: paper|assumed}");
  const std::string given_unit = node["unit"] ? textOf(node["unit"], key + ".unit") : "";
  scale = 1.0;
  if (given_unit == "deg" && unit == "rad") {
    scale = std::numbers::pi / 180.0;
  } else if (given_unit != unit) {
    fail(key, "expected unit '" + unit + "', got '" + given_unit + "'");
  }
  const std::string source = node["source"] ? textOf(node["source"], key + ".source") : "";
  if (source != "paper" && source != "assumed")
    fail(key, "source must be 'paper' or 'assumed', got '" + source + "'");
  return node["value"];
}

double ConfigDocument::scalar(const YAML::Node& node, const std::string& key, double scale) const {
  if (!node.IsScalar())
    fail(key, "expected a number at line " + std::to_string(node.Mark().line + 1));
  const std::string text = node.Scalar();
  // YAML spells non-finite numbers .nan, .inf, -.inf: name them as such, not as non-numbers.
  if (text.find("nan") != std::string::npos || text.find("inf") != std::string::npos ||
      text.find("NaN") != std::string::npos || text.find("Inf") != std::string::npos)
    fail(key, "expected a finite number, got '" + text + "'");
  double value = 0.0;
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    fail(key, "expected a number, got '" + text + "'");
  }
  if (!std::isfinite(value)) fail(key, "expected a finite number, got '" + text + "'");
  return value * scale;
}

double ConfigDocument::number(const std::string& key, const std::string& unit) const {
  double scale = 1.0;
  const YAML::Node value = entry(key, unit, scale);
  return scalar(value, key, scale);
}

std::vector<double> ConfigDocument::numbers(const std::string& key, const std::string& unit,
                                            std::size_t count) const {
  double scale = 1.0;
  const YAML::Node value = entry(key, unit, scale);
  if (!value.IsSequence() || value.size() != count)
    fail(key, "expected a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(scalar(value[i], key + "[" + std::to_string(i) + "]", scale));
  return out;
}

}  // namespace nacelle::config
