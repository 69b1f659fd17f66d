// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/identification_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

namespace nacelle::identify {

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

std::vector<IdentifiedKey> dextarConfigKeys(const id::FiveBarIdentification& r) {
  const auto& s = r.solution;
  const auto motors = [&](const std::string& key, const std::string& unit, int first) {
    IdentifiedKey k{key, unit, true, {}, {}, {}, {}};
    for (int i = 0; i < 2; ++i) {
      const int p = first + i;
      k.nominal.push_back(r.nominal[p]);
      k.identified.push_back(s.value[p]);
      k.sigma_percent.push_back(s.sigma_percent[p]);
      k.base.push_back(s.base[static_cast<std::size_t>(p)]);
    }
    return k;
  };
  std::vector<IdentifiedKey> keys;
  keys.push_back(motors("model.motor_inertia", "kg*m^2", id::kMotorInertia));
  keys.push_back(motors("model.coulomb", "N*m", id::kMotorCoulomb));
  keys.push_back(motors("model.viscous", "N*m*s/rad", id::kMotorViscous));
  keys.push_back({"model.platform_mass",
                  "kg",
                  false,
                  {r.nominal[id::kPlatformMass]},
                  {s.value[id::kPlatformMass]},
                  {s.sigma_percent[id::kPlatformMass]},
                  {s.base[static_cast<std::size_t>(id::kPlatformMass)]}});
  return keys;
}

std::vector<std::string> unphysicalDextar(const std::vector<IdentifiedKey>& keys) {
  std::vector<std::string> out;
  for (const IdentifiedKey& k : keys) {
    const bool friction = k.key == "model.coulomb" || k.key == "model.viscous";
    for (std::size_t i = 0; i < k.identified.size(); ++i)
      if (friction ? !(k.identified[i] >= 0.0) : !(k.identified[i] > 0.0))
        out.push_back(k.key + (k.per_drive ? "[" + std::to_string(i) + "]" : "") + " = " +
                      std::to_string(k.identified[i]) + " " + k.unit);
  }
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

/// {value, unit, source: assumed} in flow style: the plant's truth, as a config holds it.
YAML::Node assumedEntry(const YAML::Node& value, const std::string& unit) {
  YAML::Node entry(YAML::NodeType::Map);
  entry["value"] = value;
  entry["unit"] = unit;
  entry["source"] = "assumed";
  entry.SetStyle(YAML::EmitterStyle::Flow);
  return entry;
}

/// A flow-style list of numbers already formatted.
YAML::Node flowList(const std::vector<std::string>& values) {
  YAML::Node node(YAML::NodeType::Sequence);
  for (const std::string& v : values) node.push_back(v);
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

/// An identified key's entry: its value and nominal, %σ, date and run.
YAML::Node identifiedEntry(const YAML::Node& value, const YAML::Node& nominal,
                           const IdentifiedKey& k, const std::string& date,
                           const std::string& run) {
  YAML::Node entry(YAML::NodeType::Map);
  entry["value"] = value;
  entry["unit"] = k.unit;
  entry["source"] = "identified";
  entry["nominal"] = nominal;
  entry["sigma_percent"] = plain(largest(k.sigma_percent));
  entry["date"] = date;
  entry["run"] = run;
  entry.SetStyle(YAML::EmitterStyle::Flow);
  return entry;
}

/// `root` into `out` under a comment; a UsageError if it cannot be written.
void writeYaml(const std::filesystem::path& out, const YAML::Node& root,
               const std::string& comment) {
  YAML::Emitter yaml;
  yaml << YAML::Comment(comment) << YAML::Newline << root;
  std::ofstream file(out);
  file << yaml.c_str() << '\n';
  if (!file) throw CannotWrite("cannot write " + out.string());
}

}  // namespace

void writeIdentifiedConfig(const std::filesystem::path& source_config,
                           const std::filesystem::path& out, const std::vector<IdentifiedKey>& keys,
                           const plant::ArchiPlantTruth& plant, const std::string& date,
                           const std::string& run, const std::string& program) {
  YAML::Node root = YAML::LoadFile(source_config.string());
  const auto drives = [](const archi::DriveVector& v) {
    return flowList({exact(v[0]), exact(v[1]), exact(v[2]), exact(v[3])});
  };
  YAML::Node truth(YAML::NodeType::Map);
  truth["masses"]["carriage_mass"] = assumedEntry(drives(plant.carriage_mass), "kg");
  truth["masses"]["nacelle_mass"] = assumedEntry(YAML::Node(exact(plant.nacelle_mass)), "kg");
  truth["masses"]["arm_mass"] = assumedEntry(YAML::Node(exact(plant.arm_mass)), "kg");
  truth["masses"]["nacelle_inertia"] =
      assumedEntry(YAML::Node(exact(plant.nacelle_inertia)), "kg*m^2");
  truth["friction"]["viscous"] = assumedEntry(drives(plant.viscous_friction), "N*s/m");
  truth["friction"]["coulomb"] = assumedEntry(drives(plant.coulomb_friction), "N");
  truth["drives"]["force_gain"] = assumedEntry(drives(plant.force_gain), "1");
  root["simulation"]["plant"] = truth;
  for (const IdentifiedKey& k : keys) {
    if (k.identified.empty()) continue;
    const std::size_t dot = k.key.find('.');
    root[k.key.substr(0, dot)][k.key.substr(dot + 1)] = identifiedEntry(
        YAML::Node(plain(mean(k.identified))), YAML::Node(plain(k.nominal.front())), k, date, run);
  }
  writeYaml(out, root,
            "Identified by " + program + " on " + date + " (" + run + ") from " +
                source_config.string() +
                ". A drive's list of values is written as the drives' mean, as the "
                "controller's model holds one; report.json has each drive's.");
}

void writeIdentifiedDextarConfig(const std::filesystem::path& source_config,
                                 const std::filesystem::path& out,
                                 const std::vector<IdentifiedKey>& keys,
                                 const plant::FiveBarPlantParameters& plant,
                                 const std::string& date, const std::string& run,
                                 const std::string& program) {
  YAML::Node root = YAML::LoadFile(source_config.string());
  const auto motors = [](const double(&v)[2]) { return flowList({exact(v[0]), exact(v[1])}); };
  YAML::Node truth(YAML::NodeType::Map);
  truth["motor_inertia"] = assumedEntry(motors(plant.motor_inertia), "kg*m^2");
  truth["coulomb"] = assumedEntry(motors(plant.coulomb), "N*m");
  truth["viscous"] = assumedEntry(motors(plant.viscous), "N*m*s/rad");
  truth["platform_mass"] = assumedEntry(YAML::Node(exact(plant.platform_mass)), "kg");
  root["simulation"]["plant"] = truth;
  for (const IdentifiedKey& k : keys) {
    if (k.identified.empty()) continue;
    std::vector<std::string> values, nominal;
    for (std::size_t i = 0; i < k.identified.size(); ++i) {
      values.push_back(plain(k.identified[i]));
      nominal.push_back(plain(k.nominal[i]));
    }
    const std::size_t dot = k.key.find('.');
    root[k.key.substr(0, dot)][k.key.substr(dot + 1)] = identifiedEntry(
        k.per_drive ? flowList(values) : YAML::Node(values.front()),
        k.per_drive ? flowList(nominal) : YAML::Node(nominal.front()), k, date, run);
  }
  writeYaml(out, root,
            "Identified by " + program + " on " + date + " (" + run + ") from " +
                source_config.string() + "; sigma_percent is the largest of the motors'.");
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
  if (!file) throw CannotWrite("cannot write " + out.string());
}

}  // namespace nacelle::identify
