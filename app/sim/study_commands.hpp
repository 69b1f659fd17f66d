// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-sim's studies: `study FILE --out DIR` runs a study file's cells on every core into
// DIR (resumable, shardable), `study merge OUT DIR...` joins the shards.

#include <CLI/CLI.hpp>

namespace nacelle::sim {

void addStudyCommands(CLI::App& app);

}  // namespace nacelle::sim
