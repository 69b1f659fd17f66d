// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Trajectory programs on disk: YAML, `format: nacelle-program`, `version: 1`, `robot:`, a list
// of `steps:` and an optional `repeat:`. Every value is checked on load; a bad one is reported
// with the file, the step and the key ("prog.yaml: step 3 (move): duration: must be in
// (0, 600] s, got -1"), like the robot configurations.

#include <filesystem>
#include <string>

#include "config/config_error.hpp"
#include "program/program.hpp"

namespace nacelle::config {

inline constexpr int kProgramVersion = 1;
inline constexpr int kMaxProgramSteps = 1000;
inline constexpr int kMaxProgramRepeat = 10000;

/// Loads and checks `file`. A non-empty `robot` ("archi", "dextar") refuses a program for the
/// other robot. Throws ConfigError.
program::Program loadProgram(const std::filesystem::path& file, const std::string& robot = {});
/// The same from YAML text; `name` stands for the file in messages.
program::Program parseProgram(const std::string& text, const std::string& name,
                              const std::string& robot = {});

/// The program as YAML that loadProgram reads back to the same program.
std::string programYaml(const program::Program& program);

}  // namespace nacelle::config
