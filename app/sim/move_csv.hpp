// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Time series of a simulated move as CSV: a header row, one row per control cycle, SI units;
// PlotJuggler and spreadsheets open it as is.

#include <filesystem>

#include "experiment/archi_move_experiment.hpp"

namespace nacelle::sim {

/// Writes `run` to `file`; throws std::runtime_error naming the file if it cannot be written
/// completely.
void writeMoveCsv(const std::filesystem::path& file, const experiment::MoveRun& run);

}  // namespace nacelle::sim
