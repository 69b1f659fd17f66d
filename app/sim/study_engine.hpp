// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim's study engine: the robot configuration read at every sweep point (each point's
// values checked as the file's are), then core's engine (core/experiment/study_engine).

#include <memory>
#include <string>

#include "experiment/study_engine.hpp"
#include "sim/study_file.hpp"

namespace nacelle::sim {

using experiment::cellKey;
using experiment::cellKeyOfRow;
using experiment::ReusableCells;
using experiment::StudyColumn;
using experiment::studyColumns;
using experiment::StudyEngine;
using experiment::studyHash;
using experiment::studyHeader;

/// The study's engine on the robot configuration `config_file`; throws UsageError when the
/// configuration is refused or does not fit the study (a random box with too few reachable
/// goals, a stiffness scale on a rigid loop, η beyond the torque limit), or a sweep point puts
/// a value outside the range the configuration allows (named by its study key and line).
std::unique_ptr<StudyEngine> makeStudyEngine(const StudySpec& spec, const std::string& config_file);

}  // namespace nacelle::sim
