// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// PNG figures of DexTAR crossings, after the paper's Figs. 6 and 7 (torques, joint errors),
// with δ and σ beside them, and the heat map of crossing margin. GUI thread; needs a
// QApplication, offscreen is fine.

#include <filesystem>
#include <string>
#include <vector>

#include "experiment/dextar_crossing_experiment.hpp"

namespace nacelle::ui {

/// Writes `<prefix>-torques.png`, `-joint-errors.png`, `-delta-sigma.png` and `-path.png` into
/// `dir`; returns the files. Throws std::runtime_error naming a file it could not write.
std::vector<std::filesystem::path> writeCrossingFigures(const std::filesystem::path& dir,
                                                        const std::string& prefix,
                                                        const experiment::CrossingRun& run,
                                                        double torque_limit);

/// One trajectory duration of the crossing map, for one sign of η.
struct CrossingMapRow {
  int sign = 1;  ///< η = sign · magnitude · [−1, 1]
  double duration = 0.0, crossing_speed = 0.0;
  double stiffness_scale = 1.0;  ///< of the loop's k_eff (the stiffness map's rows)
  std::vector<experiment::CrossingSummary> cells;  ///< one per magnitude
};

struct CrossingMap {
  std::vector<double> magnitudes;  ///< N·m
  std::vector<CrossingMapRow> rows;
  /// Rows by crossing speed, or (stiffness map) by k_eff scale at one speed.
  bool rows_by_stiffness = false;
  std::string subtitle;  ///< under the heading: the plant the map was made with
};

/// Two heat maps side by side (η along [−1, 1] and along [1, −1]): crossing speed against
/// overconstraint magnitude, coloured by the max joint error, failed crossings marked.
void writeCrossingMap(const std::filesystem::path& file, const CrossingMap& map);

}  // namespace nacelle::ui
