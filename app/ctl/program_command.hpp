// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl program check FILE / program run FILE: a trajectory program against a running
// nacelle-rt. `check` previews it from the robot's current pose, strategy and preload (no
// slot taken, nothing moves); `run` checks it, then sends its steps one after the other,
// heartbeating like `move`, and returns when the program has ended.

#include "ctl/command.hpp"

namespace nacelle::ctl {

/// Adds `program check` and `program run` to `app`. Exit status: 0 ok / done, 1 refused or the
/// program did not complete, 2 bad usage.
void addProgramCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
