// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The figure of a swept study (nacelle-sim study plot): what each cell measured against each
// swept parameter, a panel a parameter, a colour a strategy (or tracker). A design's points
// spread over every parameter at once, so each panel shows one parameter's effect with the
// others' scatter around it, which is what a researcher first looks at before a model.

#include <filesystem>
#include <string>
#include <vector>

namespace nacelle::ui {

struct SweepFigure {
  std::string title, subtitle, y_label;
  std::vector<std::string> parameters;  ///< a panel each: "control.natural_frequency (Hz)"
  std::vector<bool> log;                ///< by parameter: a log axis (its values log-spaced)
  std::vector<std::string> series;      ///< a colour each: strategies, trackers
  struct Cell {
    std::vector<double> x;  ///< by parameter
    double y = 0.0;
    std::size_t series = 0;
    bool filled = true;  ///< hollow: the cell's other outcome (DexTAR: blocked, not crossed)
  };
  std::vector<Cell> cells;
  std::string hollow_means;  ///< the legend's word for a hollow mark ("" when none is)
};

/// Throws std::runtime_error when there is nothing to draw or the file cannot be written.
void writeSweepFigure(const std::filesystem::path& file, const SweepFigure& figure);

}  // namespace nacelle::ui
