// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/config_value.hpp"

#include <cmath>
#include <optional>

#include "config/text_file.hpp"
#include "units/angles.hpp"

namespace nacelle::config {

ConfigDocument::ConfigDocument(const std::filesystem::path& file, const std::string& robot)
    : file_(file.string(), readTextFile(file, "robot configuration")) {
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
  const std::optional<YamlField> node = walk(file_.root(), key, key, false);
  return node && node->present();
}

std::string ConfigDocument::word(const std::string& key, const std::vector<std::string>& allowed,
                                 const std::string& otherwise) const {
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
  field(key).fail(problem);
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
  double scale = 1.0;
  const YamlField value = entry(key, unit, scale);
  // The range in the file's unit, so that "85 deg" is compared with "1 to 89 deg".
  return value.number(low / scale, high / scale, scale == 1.0 ? unit : "deg") * scale;
}

std::vector<double> ConfigDocument::numbers(const std::string& key, const std::string& unit,
                                            std::size_t count, double low, double high) const {
  double scale = 1.0;
  const YamlField value = entry(key, unit, scale);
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
  double scale = 1.0;
  const YamlField value = entry(key, "1", scale);
  const double v = value.number(low, high, "");
  if (v != std::floor(v)) value.fail("expected a whole number, got " + std::to_string(v));
  return static_cast<int>(v);
}

std::vector<int> ConfigDocument::signs(const std::string& key, std::size_t count) const {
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

}  // namespace nacelle::config
