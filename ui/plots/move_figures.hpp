// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// PNG figures of a simulated move, after the ARCHI paper's Figs. 9–15: Cartesian errors,
// velocities, accelerations, the drive forces of a strategy, and their null-space projection.
// GUI thread (QCustomPlot is a QWidget); needs a QApplication, offscreen is fine.

#include <filesystem>
#include <string>
#include <vector>

#include "experiment/archi_move_experiment.hpp"

namespace nacelle::ui {

/// Writes `<prefix>-errors.png`, `-forces.png`, `-null-projection.png` and, when `with_motion`,
/// `velocities.png` and `accelerations.png` into `dir`; returns the files written. Throws
/// std::runtime_error naming a file it could not write.
std::vector<std::filesystem::path> writeMoveFigures(const std::filesystem::path& dir,
                                                    const std::string& prefix,
                                                    const std::string& title,
                                                    const experiment::MoveRun& run,
                                                    bool with_motion);

}  // namespace nacelle::ui
