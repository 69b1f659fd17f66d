// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/config_value.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "config/text_file.hpp"
#include "units/angles.hpp"

namespace nacelle::config {

ConfigDocument::ConfigDocument(const std::filesystem::path& file, const std::string& robot)
    : ConfigDocument(file.string(), readTextFile(file, "robot configuration"), robot) {}

ConfigDocument::ConfigDocument(std::string name, const std::string& text, const std::string& robot)
    : file_(std::move(name), text) {
  const YamlField root = file_.root();
  if (!root.isMap()) root.fail("expected a mapping at the top level (format: nacelle-robot, ...)");
  const std::string format = root.at("format").text();
  if (format != "nacelle-robot")
    root.at("format").fail("expected 'nacelle-robot', got " + inQuotes(format));
  const std::string version = root.at("version").text();
  if (version != "1")
    root.at("version").fail("this Nacelle reads version 1, the file is version " +
                            inQuotes(version));
  const std::string given_robot = root.at("robot").text();
  if (given_robot != robot)
    root.at("robot").fail("expected '" + robot + "', got " + inQuotes(given_robot));
}

namespace {

/// A number as a person writes it (25, 0.001, 1e+06), for messages.
std::string plain(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

/// The entry at `key` ("name" or "section.name...") under `node`, each level before the last a
/// mapping; nullopt where a level is missing. Recursive, not a loop of assignments: assigning
/// a yaml-cpp node overwrites the node it refers to (the document), not the reference.
std::optional<YamlField> walk(const YamlField& node, const std::string& key,
                              const std::string& whole, bool missing_fails) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) return node.at(key);
  const YamlField section = node.at(key.substr(0, dot));
  if (!section.present()) {
    if (missing_fails) section.fail("missing (needed for " + whole + ")");
    return std::nullopt;
  }
  if (!section.isMap()) section.fail("expected a mapping of values, got " + section.shape());
  return walk(section, key.substr(dot + 1), whole, missing_fails);
}

}  // namespace

YamlField ConfigDocument::field(const std::string& key) const {
  return *walk(file_.root(), key, key, true);
}

bool ConfigDocument::has(const std::string& key) const {
  if (overridden(key)) return true;
  const std::optional<YamlField> node = walk(file_.root(), key, key, false);
  return node && node->present();
}

std::string ConfigDocument::word(const std::string& key, const std::vector<std::string>& allowed,
                                 const std::string& otherwise) const {
  if (const ConfigOverride* o = overrideOf(key, 0)) failOverride(*o, "is a word, not a number");
  if (!has(key)) return otherwise;
  const YamlField node = field(key);
  if (!node.isScalar()) node.fail("expected a word, got " + node.shape());
  const std::string given = node.text();
  std::string choices;
  for (const std::string& a : allowed) {
    if (a == given) return given;
    choices += (choices.empty() ? "" : " or ") + a;
  }
  node.fail("expected " + choices + ", got " + inQuotes(given));
}

void ConfigDocument::onlyKeys(const std::string& key, const std::set<std::string>& allowed) const {
  if (!has(key)) return;
  const YamlField node = field(key);
  if (!node.isMap()) node.fail("expected a mapping, got " + node.shape());
  node.onlyKeys(allowed);
}

void ConfigDocument::fail(const std::string& key, const std::string& problem) const {
  // A rule across keys broken under overrides: said with the values that broke it, which the
  // file's lines do not show.
  std::string under;
  for (const ConfigOverride& o : overrides_)
    under += (under.empty() ? " (with the study's " : ", ") + o.key +
             (o.index > 0 ? "[" + std::to_string(o.index) + "]" : "") + " = " + plain(o.value) +
             (o.unit == "1" ? "" : " " + o.unit);
  if (!under.empty()) under += ")";
  for (const ConfigOverride& o : overrides_)
    if (o.key == key) failOverride(o, problem + under);
  field(key).fail(problem + under);
}

void ConfigDocument::setOverrides(std::vector<ConfigOverride> overrides) {
  overrides_ = std::move(overrides);
  used_.assign(overrides_.size(), false);
}

void ConfigDocument::checkOverridesUsed() const {
  for (std::size_t i = 0; i < overrides_.size(); ++i)
    if (!used_[i])
      failOverride(overrides_[i], "is not a number the " + file_.name() +
                                      " robot configuration reads (misspelt, or a key its "
                                      "other settings leave unread)");
}

const ConfigOverride* ConfigDocument::overrideOf(const std::string& key, std::size_t index) const {
  for (std::size_t i = 0; i < overrides_.size(); ++i)
    if (overrides_[i].key == key && overrides_[i].index == index) {
      used_[i] = true;
      return &overrides_[i];
    }
  return nullptr;
}

bool ConfigDocument::overridden(const std::string& key) const {
  for (const ConfigOverride& o : overrides_)
    if (o.key == key) return true;
  return false;
}

double ConfigDocument::overrideValue(const ConfigOverride& o, const std::string& unit, double low,
                                     double high) const {
  double scale = 1.0;
  if (o.unit == "deg" && unit == "rad") {
    scale = units::kRadiansPerDegree;
  } else if (o.unit != unit) {
    failOverride(o, "expected unit '" + unit + "' (as the robot configuration's " + o.key +
                        "), got " + inQuotes(o.unit));
  }
  if (!std::isfinite(o.value) || !(o.value >= low / scale && o.value <= high / scale))
    failOverride(o, "expected " +
                        describeRange(low / scale, high / scale, scale == 1.0 ? unit : "deg") +
                        ", got " + plain(o.value));
  return o.value * scale;
}

void ConfigDocument::failOverride(const ConfigOverride& o, const std::string& problem) const {
  throw ConfigError(o.origin + ": " + problem);
}

YamlField ConfigDocument::entry(const std::string& key, const std::string& unit,
                                double& scale) const {
  const YamlField node = field(key);
  if (!node.present()) node.fail("missing");
  if (!node.isMap() || !node.at("value").present())
    node.fail("expected {value: ..., unit: " + unit + ", source: paper|assumed|identified}, got " +
              node.shape());
  const YamlField source_field = node.at("source");
  const std::string source = source_field.present() ? source_field.text() : "";
  // An identified value (nacelle-sim identify) says when and from which run, with its %σ and
  // the nominal value it replaced; the loader uses only the value.
  if (source == "identified")
    node.onlyKeys({"value", "unit", "source", "nominal", "sigma_percent", "date", "run"});
  else
    node.onlyKeys({"value", "unit", "source"});
  const YamlField unit_field = node.at("unit");
  const std::string given_unit = unit_field.present() ? unit_field.text() : "";
  scale = 1.0;
  if (given_unit == "deg" && unit == "rad") {
    scale = units::kRadiansPerDegree;
  } else if (given_unit != unit) {
    (unit_field.present() ? unit_field : node)
        .fail("expected unit '" + unit + "', got " + inQuotes(given_unit));
  }
  if (source != "paper" && source != "assumed" && source != "identified")
    (source_field.present() ? source_field : node)
        .fail("source must be 'paper', 'assumed' or 'identified', got " + inQuotes(source));
  // Messages name the entry ("geometry.arm_length"), not its "value" member.
  return node.at("value").named(key);
}

double ConfigDocument::number(const std::string& key, const std::string& unit, double low,
                              double high) const {
  if (const ConfigOverride* o = overrideOf(key, 0)) return overrideValue(*o, unit, low, high);
  for (const ConfigOverride& o : overrides_)
    if (o.key == key) failOverride(o, "is one number, not a list: sweep it without [index]");
  double scale = 1.0;
  const YamlField value = entry(key, unit, scale);
  // The range in the file's unit, so that "85 deg" is compared with "1 to 89 deg".
  return value.number(low / scale, high / scale, scale == 1.0 ? unit : "deg") * scale;
}

std::vector<double> ConfigDocument::numbers(const std::string& key, const std::string& unit,
                                            std::size_t count, double low, double high) const {
  if (overridden(key)) return overriddenNumbers(key, unit, count, low, high);
  double scale = 1.0;
  return listOf(entry(key, unit, scale), scale, unit, count, low, high);
}

std::vector<double> ConfigDocument::listOf(const YamlField& value, double scale,
                                           const std::string& unit, std::size_t count, double low,
                                           double high) const {
  if (!value.isList() || value.size() != count)
    value.fail("expected a list of " + std::to_string(count) + " numbers, got " +
               (value.isList() ? std::to_string(value.size()) : value.shape()));
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(value.at(i).number(low / scale, high / scale, scale == 1.0 ? unit : "deg") *
                  scale);
  return out;
}

int ConfigDocument::whole(const std::string& key, int low, int high) const {
  if (const ConfigOverride* o = overrideOf(key, 0)) {
    const double v = overrideValue(*o, "1", low, high);
    if (v != std::floor(v)) failOverride(*o, "expected a whole number, got " + plain(v));
    return static_cast<int>(v);
  }
  double scale = 1.0;
  const YamlField value = entry(key, "1", scale);
  const double v = value.number(low, high, "");
  if (v != std::floor(v)) value.fail("expected a whole number, got " + std::to_string(v));
  return static_cast<int>(v);
}

std::vector<int> ConfigDocument::signs(const std::string& key, std::size_t count) const {
  for (const ConfigOverride& o : overrides_)
    if (o.key == key) failOverride(o, "is a sign (-1 or 1), which a study does not sweep");
  double scale = 1.0;
  const YamlField value = entry(key, "1", scale);
  std::vector<int> out;
  const auto sign = [&](const YamlField& f) {
    const double v = f.number();
    if (v != 1.0 && v != -1.0) f.fail("must be -1 or 1, got " + shortened(f.text()));
    out.push_back(v > 0 ? 1 : -1);
  };
  if (count == 1) {
    sign(value);
  } else {
    if (!value.isList() || value.size() != count)
      value.fail("expected a list of " + std::to_string(count) + " signs (-1 or 1)");
    for (std::size_t i = 0; i < count; ++i) sign(value.at(i));
  }
  return out;
}

std::vector<double> ConfigDocument::overriddenNumbers(const std::string& key,
                                                      const std::string& unit, std::size_t count,
                                                      double low, double high) const {
  std::vector<double> out;
  if (const ConfigOverride* whole = overrideOf(key, 0)) {
    // One value for every element: the plant's four carriages of one mass.
    out.assign(count, overrideValue(*whole, unit, low, high));
  } else {
    const std::optional<YamlField> node = walk(file_.root(), key, key, false);
    if (!node || !node->present())
      for (const ConfigOverride& o : overrides_)
        if (o.key == key)
          failOverride(o, "the robot configuration gives no " + key +
                              " whose element to replace: sweep the whole key (without [index])");
    double scale = 1.0;
    out = listOf(entry(key, unit, scale), scale, unit, count, low, high);
  }
  for (const ConfigOverride& o : overrides_) {
    if (o.key != key || o.index == 0) continue;
    if (o.index > count)
      failOverride(o, "has " + std::to_string(count) + " elements (index 1 to " +
                          std::to_string(count) + ")");
    out[o.index - 1] = overrideValue(*overrideOf(key, o.index), unit, low, high);
  }
  return out;
}

}  // namespace nacelle::config
