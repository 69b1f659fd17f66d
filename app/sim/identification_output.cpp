// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/identification_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "sim/number_list.hpp"

namespace nacelle::sim {

using identification::ArchiIdentification;
namespace id = identification;

std::vector<IdentifiedKey> archiConfigKeys(const archi::ArchiModel& m,
                                           const ArchiIdentification& result) {
  const auto& s = result.solution;
  const double arms = 2.0 * m.arm_mass, d2 = m.nacelle_half_width * m.nacelle_half_width;
  // %σ of a value that differs from its parameter by a nominal constant: the same σ over
  // the value.
  const auto one = [&](const std::string& key, const std::string& unit, double nominal, int p,
                       double shift) {
    IdentifiedKey k{key, unit, false, {nominal}, {}, {}, {s.base[static_cast<std::size_t>(p)]}};
    const double value = s.value[p] - shift;
    k.identified = {value};
    k.sigma_percent = {s.sigma_percent[p] * std::abs(s.value[p]) / std::abs(value)};
    return k;
  };
  const auto each = [&](const std::string& key, const std::string& unit, double nominal, int first,
                        double shift) {
    IdentifiedKey k{key, unit, true, std::vector<double>(4, nominal), {}, {}, {}};
    for (int i = 0; i < 4; ++i) {
      const int p = first + i;
      const double value = s.value[p] - shift;
      k.identified.push_back(value);
      k.sigma_percent.push_back(s.sigma_percent[p] * std::abs(s.value[p]) / std::abs(value));
      k.base.push_back(s.base[static_cast<std::size_t>(p)]);
    }
    return k;
  };
  std::vector<IdentifiedKey> keys;
  keys.push_back(
      each("masses.carriage_mass", "kg", m.carriage_mass, id::kDriveMass, 0.5 * m.arm_mass));
  keys.push_back(one("masses.nacelle_mass", "kg", m.nacelle_mass, id::kTranslatingMass, arms));
  keys.push_back(
      one("masses.nacelle_inertia", "kg*m^2", m.nacelle_inertia, id::kRotatingInertia, arms * d2));
  keys.push_back({"masses.arm_mass", "kg", false, {m.arm_mass}, {}, {}, {false}});
  keys.push_back(each("friction.viscous", "N*s/m", m.viscous_friction, id::kViscousFriction, 0.0));
  keys.push_back(each("friction.coulomb", "N", m.coulomb_friction, id::kCoulombFriction, 0.0));
  return keys;
}

std::vector<std::string> unphysical(const std::vector<IdentifiedKey>& keys) {
  std::vector<std::string> out;
  for (const IdentifiedKey& k : keys)
    for (std::size_t i = 0; i < k.identified.size(); ++i)
      if (!(k.identified[i] > 0.0))
        out.push_back(k.key + (k.per_drive ? "[" + std::to_string(i) + "]" : "") + " = " +
                      std::to_string(k.identified[i]) + " " + k.unit);
  return out;
}

namespace {

/// 3.15, not yaml-cpp's 3.1499999999999999 (a node converts a double when it is assigned, with
/// 17 digits): 12 are far more than any identified value carries.
std::string plain(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", v);
  return text;
}

/// Every digit, so that the plant reads back bit for bit.
std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// Largest of the drives' %σ: the mean's own is smaller, but its drives' covariances are not
/// kept, and an upper bound does not flatter.
double largest(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

}  // namespace

void writeIdentifiedConfig(const std::filesystem::path& source_config,
                           const std::filesystem::path& out, const std::vector<IdentifiedKey>& keys,
                           const plant::ArchiPlantTruth& plant, const std::string& date,
                           const std::string& run) {
  YAML::Node root = YAML::LoadFile(source_config.string());
  const auto assumed = [](const YAML::Node& value, const std::string& unit) {
    YAML::Node entry(YAML::NodeType::Map);
    entry["value"] = value;
    entry["unit"] = unit;
    entry["source"] = "assumed";
    entry.SetStyle(YAML::EmitterStyle::Flow);
    return entry;
  };
  const auto drives = [](const archi::DriveVector& v) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (int i = 0; i < 4; ++i) list.push_back(exact(v[i]));
    list.SetStyle(YAML::EmitterStyle::Flow);
    return list;
  };
  YAML::Node truth(YAML::NodeType::Map);
  truth["masses"]["carriage_mass"] = assumed(drives(plant.carriage_mass), "kg");
  truth["masses"]["nacelle_mass"] = assumed(YAML::Node(exact(plant.nacelle_mass)), "kg");
  truth["masses"]["arm_mass"] = assumed(YAML::Node(exact(plant.arm_mass)), "kg");
  truth["masses"]["nacelle_inertia"] = assumed(YAML::Node(exact(plant.nacelle_inertia)), "kg*m^2");
  truth["friction"]["viscous"] = assumed(drives(plant.viscous_friction), "N*s/m");
  truth["friction"]["coulomb"] = assumed(drives(plant.coulomb_friction), "N");
  truth["drives"]["force_gain"] = assumed(drives(plant.force_gain), "1");
  root["simulation"]["plant"] = truth;
  for (const IdentifiedKey& k : keys) {
    if (k.identified.empty()) continue;
    const std::size_t dot = k.key.find('.');
    YAML::Node entry(YAML::NodeType::Map);
    entry["value"] = plain(mean(k.identified));
    entry["unit"] = k.unit;
    entry["source"] = "identified";
    entry["nominal"] = plain(k.nominal.front());
    entry["sigma_percent"] = plain(largest(k.sigma_percent));
    entry["date"] = date;
    entry["run"] = run;
    entry.SetStyle(YAML::EmitterStyle::Flow);
    root[k.key.substr(0, dot)][k.key.substr(dot + 1)] = entry;
  }
  YAML::Emitter yaml;
  yaml << YAML::Comment("Identified by nacelle-sim identify on " + date + " (" + run + ") from " +
                        source_config.string() +
                        ". A drive's list of values is written as the drives' mean, as the "
                        "controller's model holds one; report.json has each drive's.");
  yaml << YAML::Newline << root;
  std::ofstream file(out);
  file << yaml.c_str() << '\n';
  if (!file) throw UsageError("--out: cannot write " + out.string());
}

void writeIdentifiedDextarConfig(const std::filesystem::path& source_config,
                                 const std::filesystem::path& out,
                                 const std::vector<IdentifiedKey>& keys,
                                 const plant::FiveBarPlantParameters& plant,
                                 const std::string& date, const std::string& run) {
  YAML::Node root = YAML::LoadFile(source_config.string());
  const auto assumed = [](const YAML::Node& value, const std::string& unit) {
    YAML::Node entry(YAML::NodeType::Map);
    entry["value"] = value;
    entry["unit"] = unit;
    entry["source"] = "assumed";
    entry.SetStyle(YAML::EmitterStyle::Flow);
    return entry;
  };
  const auto list = [](const std::vector<std::string>& values) {
    YAML::Node node(YAML::NodeType::Sequence);
    for (const std::string& v : values) node.push_back(v);
    node.SetStyle(YAML::EmitterStyle::Flow);
    return node;
  };
  YAML::Node truth(YAML::NodeType::Map);
  truth["motor_inertia"] =
      assumed(list({exact(plant.motor_inertia[0]), exact(plant.motor_inertia[1])}), "kg*m^2");
  truth["coulomb"] = assumed(list({exact(plant.coulomb[0]), exact(plant.coulomb[1])}), "N*m");
  truth["viscous"] = assumed(list({exact(plant.viscous[0]), exact(plant.viscous[1])}), "N*m*s/rad");
  truth["platform_mass"] = assumed(YAML::Node(exact(plant.platform_mass)), "kg");
  root["simulation"]["plant"] = truth;
  for (const IdentifiedKey& k : keys) {
    if (k.identified.empty()) continue;
    const std::size_t dot = k.key.find('.');
    YAML::Node entry(YAML::NodeType::Map);
    std::vector<std::string> values, nominal, sigma;
    for (std::size_t i = 0; i < k.identified.size(); ++i) {
      values.push_back(plain(k.identified[i]));
      nominal.push_back(plain(k.nominal[i]));
      sigma.push_back(plain(k.sigma_percent[i]));
    }
    entry["value"] = k.per_drive ? list(values) : YAML::Node(values.front());
    entry["unit"] = k.unit;
    entry["source"] = "identified";
    entry["nominal"] = k.per_drive ? list(nominal) : YAML::Node(nominal.front());
    entry["sigma_percent"] = plain(largest(k.sigma_percent));
    entry["date"] = date;
    entry["run"] = run;
    entry.SetStyle(YAML::EmitterStyle::Flow);
    root[k.key.substr(0, dot)][k.key.substr(dot + 1)] = entry;
  }
  YAML::Emitter yaml;
  yaml << YAML::Comment("Identified by nacelle-sim identify on " + date + " (" + run + ") from " +
                        source_config.string() + "; sigma_percent is the largest of the motors'.");
  yaml << YAML::Newline << root;
  std::ofstream file(out);
  file << yaml.c_str() << '\n';
  if (!file) throw UsageError("--out: cannot write " + out.string());
}

void writeReport(const std::filesystem::path& out, double condition_number,
                 const std::vector<IdentifiedKey>& keys, double validation_rms_error_percent,
                 const std::vector<double>& offsets) {
  using nlohmann::json;
  json parameters = json::object();
  for (const IdentifiedKey& k : keys) {
    const auto numbers = [&](const std::vector<double>& v) -> json {
      if (v.empty()) return nullptr;
      json list = json::array();
      for (double x : v) list.push_back(std::isfinite(x) ? json(x) : json(nullptr));
      return k.per_drive ? list : list[0];
    };
    json base = json::array();
    for (bool b : k.base) base.push_back(b);
    parameters[k.key] = {{"nominal", numbers(k.nominal)},
                         {"identified", numbers(k.identified)},
                         {"sigma_percent", numbers(k.sigma_percent)},
                         {"base", k.per_drive ? base : base[0]}};
  }
  const json report = {{"condition_number", condition_number},
                       {"parameters", parameters},
                       {"validation", {{"rms_error_percent", validation_rms_error_percent}}},
                       {"offsets", offsets}};
  std::ofstream file(out);
  file << report.dump(2) << '\n';
  if (!file) throw UsageError("--out: cannot write " + out.string());
}

}  // namespace nacelle::sim
