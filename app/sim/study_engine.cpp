// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/study_engine.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "sim/number_list.hpp"

namespace nacelle::sim {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace study_setup {
namespace {

/// The robot configuration at every sweep point, each read as the loader reads a file (unit,
/// range and every rule across keys checked): a point outside them is refused before anything
/// runs, named by its study key and line.
template <class Config, class Read>
std::vector<Config> configsAtPoints(const std::string& config_file, const std::string& robot,
                                    const StudySweep& sweep,
                                    const std::vector<std::vector<double>>& points, Read read) {
  config::ConfigDocument doc(config_file, robot);
  std::vector<Config> configs;
  configs.reserve(points.size());
  for (std::size_t n = 0; n < points.size(); ++n) {
    const std::vector<double>& point = points[n];
    std::vector<config::ConfigOverride> overrides;
    for (std::size_t d = 0; d < sweep.parameters.size(); ++d) {
      const SweepParameter& p = sweep.parameters[d];
      if (p.config_key.empty()) continue;  // a study setting
      overrides.push_back({p.config_key, p.index, point[d], p.unit, p.origin});
    }
    doc.setOverrides(std::move(overrides));
    try {
      configs.push_back(read(doc));
    } catch (const config::ConfigError& e) {
      if (sweep.empty()) throw;
      throw UsageError(std::string(e.what()) + " (sweep point " + std::to_string(n + 1) + " of " +
                       std::to_string(points.size()) + ")");
    }
  }
  return configs;
}

}  // namespace
}  // namespace study_setup

std::unique_ptr<StudyEngine> makeStudyEngine(const StudySpec& spec,
                                             const std::string& config_file) {
  using namespace study_setup;
  const std::vector<std::vector<double>> points = experiment::sweepPoints(spec.sweep);
  try {
    if (spec.robot == "dextar") {
      std::vector<experiment::DextarStudySetup> setups;
      for (const config::DextarConfig& c : configsAtPoints<config::DextarConfig>(
               config_file, "dextar", spec.sweep, points,
               [](const config::ConfigDocument& doc) { return config::readDextarConfig(doc); }))
        setups.push_back({c.model, c.control, c.plant, c.loop_stiffness, c.compliant_loop});
      return experiment::makeDextarStudy(spec, std::move(setups));
    }
    std::vector<experiment::ArchiStudySetup> setups;
    for (const config::ArchiConfig& c : configsAtPoints<config::ArchiConfig>(
             config_file, "archi", spec.sweep, points,
             [](const config::ConfigDocument& doc) { return config::readArchiConfig(doc); }))
      setups.push_back({c.model, c.control, c.plant});
    return experiment::makeArchiStudy(spec, std::move(setups));
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("robot configuration: ") + e.what());
  } catch (const experiment::StudyError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace nacelle::sim
