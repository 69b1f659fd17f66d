// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl compare: one move run once per strategy by nacelle-rt, back to its start between
// runs, and the table of peak forces and tracking errors against the paper's.

#include "ctl/command.hpp"

namespace nacelle::ctl {

void addCompareCommand(CLI::App& app, const GlobalOptions& global, Commands& commands);

}  // namespace nacelle::ctl
