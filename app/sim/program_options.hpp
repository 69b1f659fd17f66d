// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The options of `check program` and `run program`, either robot's, and the program file they
// name.

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

#include "program/program.hpp"
#include "sim/robot_options.hpp"

namespace nacelle::sim {

struct ProgramOptions {
  RobotOptions robot;
  std::string file;
  std::string from;               // empty: the paper's start pose
  std::string strategy = "all";   // run: who drives; check: who starts
  double preload = std::nan("");  // NaN: the config's
  double limit = 0.0;             // 0: the drives' limit
  bool json = false;
  std::string csv_dir, plots_dir;
};

/// The options of a program command; the strategy's help and default differ between them.
void addProgramOptions(CLI::App& command, ProgramOptions& o, const char* strategy_help,
                       const char* strategy_default);

/// The program in o.file for `robot`, or a UsageError saying what is wrong with it.
program::Program loadProgramFile(const ProgramOptions& o, const std::string& robot);

}  // namespace nacelle::sim
