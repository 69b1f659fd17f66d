// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim identify --robot dextar: DexTAR's excitation designed, run on virtual time
// through its controller and simulated five-bar, identified and validated on another run;
// DIR/identified.yaml and DIR/report.json as for ARCHI.

#include <filesystem>

#include "common/identification_pipeline.hpp"
#include "sim/robot_options.hpp"

namespace nacelle::sim {

/// Throws identify::CannotIdentify when the run cannot identify.
void runDextarIdentify(const RobotOptions& robot, const std::filesystem::path& dir,
                       identify::IdentifyRun run);

}  // namespace nacelle::sim
