// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Study files: YAML, `format: nacelle-study`, `version: 1`, `robot: archi` or `dextar`, read
// into an experiment::StudySpec (core/experiment/study_spec.hpp says what each part means).
// Every key and value is checked on load through YamlFile/YamlField, and a bad one is refused
// as "FILE:LINE: key.path: problem", like the robot configurations and programs.

#include <string>

#include "experiment/study_spec.hpp"

namespace nacelle::sim {

// The study's types are the engine's (core/experiment), named here as nacelle-sim uses them.
using experiment::Distribution;
using experiment::isStudySetting;
using experiment::kMaxSobolParameters;
using experiment::kMaxStudyCells;
using experiment::kMaxSweepPoints;
using experiment::kStudyVersion;
using experiment::ScaleDraw;
using experiment::StudyAxis;
using experiment::StudySpec;
using experiment::StudySweep;
using experiment::SweepDesign;
using experiment::SweepParameter;

/// Parses and checks a study; `name` stands for the file in messages. Throws ConfigError.
StudySpec parseStudy(const std::string& text, const std::string& name);

}  // namespace nacelle::sim
