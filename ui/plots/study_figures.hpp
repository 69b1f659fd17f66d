// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Figures of a study (nacelle-sim study plot): where in the workspace one force distribution
// pays off against another, goal by goal.

#include <filesystem>
#include <string>
#include <vector>

namespace nacelle::ui {

/// One goal of a workspace grid: its peak-force ratio against min-2 per compared strategy, or
/// why it did not run.
struct WorkspaceGoal {
  double x = 0.0, y = 0.0;            ///< m
  bool ran = false;                   ///< every strategy's cell ran
  std::string status;                 ///< when not: unreachable, too-fast, over-force…
  std::vector<double> ratio_to_min2;  ///< by WorkspaceMap::strategies
};

struct WorkspaceMap {
  std::string title, subtitle;
  std::vector<std::string> strategies;  ///< each a panel: "min-inf", "two-arm"
  std::vector<WorkspaceGoal> goals;     ///< a grid: every (x, y) of the x and y lists, once
  double start_x = 0.0, start_y = 0.0;  ///< the moves' start, marked
};

/// A panel per strategy: each goal a cell coloured by its peak against min-2's on the same move
/// (blue lower, red higher, the percentage written in it); goals that did not run grey, with
/// the reason's initial (u unreachable, s too fast, f over force).
void writeWorkspaceMap(const std::filesystem::path& file, const WorkspaceMap& map);

/// The peaks of each strategy over a study's plant draws (model uncertainty).
struct PeakDistribution {
  std::string title, subtitle;
  std::vector<std::string> strategies;      ///< a box each, in this order
  std::vector<std::vector<double>> peaks;   ///< N, by strategy: every draw's peak drive force
  std::vector<std::vector<double>> ratios;  ///< by strategy: each draw's peak against min-2's
};

/// Two panels, a box per strategy (minimum, quartiles, median, maximum) and every draw as a
/// dot beside it: the peak drive force, and the peak against min-2's on the same robot.
void writePeakDistribution(const std::filesystem::path& file, const PeakDistribution& d);

}  // namespace nacelle::ui
