// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim identify --robot dextar: DexTAR's excitation designed, run on virtual time
// through its controller and simulated five-bar, identified and validated on another run;
// DIR/identified.yaml and DIR/report.json as for ARCHI.

#include <filesystem>

#include "sim/robot_options.hpp"

namespace nacelle::sim {

void runDextarIdentify(const RobotOptions& robot, const std::filesystem::path& dir, unsigned seed,
                       const std::string& date);

}  // namespace nacelle::sim
