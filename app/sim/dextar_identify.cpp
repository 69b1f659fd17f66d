// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/dextar_identify.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "common/identification_pipeline.hpp"
#include "config/resource_paths.hpp"
#include "experiment/dextar_identification_run.hpp"
#include "identification/five_bar_excitation.hpp"
#include "identification/five_bar_identification.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"

namespace nacelle::sim {
namespace {

namespace id = identification;

id::FiveBarRecording record(const config::DextarConfig& c, const id::FiveBarExcitation& e,
                            const char* what) {
  const experiment::DextarIdentificationRun run =
      experiment::runDextarExcitation(c.model, c.control, c.plant, e);
  if (!run.plant_healthy)
    throw identify::CannotIdentify(std::string("the plant failed during the ") + what);
  if (!run.mode_kept)
    throw identify::CannotIdentify(std::string("the ") + what +
                                   " changed the assembly mode (it came too close " +
                                   "to the Type 2 singularity)");
  return run.recording;
}

}  // namespace

void runDextarIdentify(const RobotOptions& robot, const std::filesystem::path& dir,
                       identify::IdentifyRun run) {
  const config::DextarConfig c = loadDextarRobot(robot);
  const std::filesystem::path config_file = robot.config.empty()
                                                ? config::defaultRobotConfig("dextar")
                                                : std::filesystem::path(robot.config);
  run.command = "nacelle-sim identify --robot dextar --seed " + std::to_string(run.seed);
  identify::identifyDextarRobot(
      c, config_file, dir, run,
      [&](const id::FiveBarExcitation& e, const char* what) { return record(c, e, what); });
}

}  // namespace nacelle::sim
