// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl program check FILE / program run FILE: a trajectory program against a running
// nacelle-rt. `check` previews it from the robot's current pose, strategy and preload (no
// slot taken, nothing moves); `run` checks it, then sends its steps one after the other,
// heartbeating like `move`, and returns when the program has ended.

#include <string>

#include <CLI/CLI.hpp>

namespace nacelle::ctl {

struct ProgramOptions {
  std::string file;
  std::string config;  ///< the robot model for the preview; empty: the shipped one
  double limit = 0.0;  ///< the force limit the preview reports against (N); 0: the drives'
};

/// Adds `program check` and `program run` to `app`; returns the `program` command.
CLI::App* addProgramCommand(CLI::App& app, ProgramOptions& options, CLI::App*& check,
                            CLI::App*& run);

/// Exit status: 0 ok / done, 1 refused or the program did not complete, 2 bad usage (thrown).
int checkProgram(const std::string& name, const ProgramOptions& options, bool json_output);
int runProgram(const std::string& name, const ProgramOptions& options, bool json_output);

}  // namespace nacelle::ctl
