#include "config/config_value.hpp"

#include <cmath>
#include <numbers>

namespace nacelle::config {

ConfigDocument::ConfigDocument(const std::filesystem::path& file, const std::string& robot)
    : file_(file.string()) {
  if (file_.empty()) throw ConfigError("no configuration file given (empty name)");
  std::error_code error;
  if (!std::filesystem::exists(file, error)) throw ConfigError(file_ + ": no such file");
  if (!std::filesystem::is_regular_file(file, error))
    throw ConfigError(file_ + ": not a regular file (a directory?)");
  try {
    root_ = YAML::LoadFile(file_);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_ + ": not valid YAML: " + e.what());
  } catch (const std::exception& e) {  // unreadable: yaml-cpp lets the stream's error through
    throw ConfigError(file_ + ": cannot read it: " + e.what());
  }
  if (!root_.IsMap()) throw ConfigError(file_ + ": expected a mapping at the top level");
  const auto text = [&](const char* key) {
    const YAML::Node node = root_[key];
    if (!node || !node.IsScalar()) fail(key, "missing");
    return node.as<std::string>();
  };
  if (text("format") != "nacelle-robot")
    fail("format", "expected 'nacelle-robot', got '" + text("format") + "'");
  if (text("version") != "1")
    fail("version", "this Nacelle reads version 1, the file is version " + text("version"));
  if (text("robot") != robot)
    fail("robot", "expected '" + robot + "', got '" + text("robot") + "'");
}

void ConfigDocument::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(file_ + ": " + key + ": " + problem);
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
  const std::string given_unit = node["unit"] ? node["unit"].as<std::string>() : "";
  scale = 1.0;
  if (given_unit == "deg" && unit == "rad") {
    scale = std::numbers::pi / 180.0;
  } else if (given_unit != unit) {
    fail(key, "expected unit '" + unit + "', got '" + given_unit + "'");
  }
  const std::string source = node["source"] ? node["source"].as<std::string>() : "";
  if (source != "paper" && source != "assumed")
    fail(key, "source must be 'paper' or 'assumed', got '" + source + "'");
  return node["value"];
}

double ConfigDocument::scalar(const YAML::Node& node, const std::string& key, double scale) const {
  if (!node.IsScalar()) fail(key, "expected a number");
  const std::string text = node.as<std::string>();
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
