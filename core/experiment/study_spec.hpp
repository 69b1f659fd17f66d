// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a study runs (nacelle-sim study): ARCHI moves × durations × profiles × strategies (×
// two-arm preloads), optionally under model uncertainty, or DexTAR's singularity crossing over
// durations × η magnitudes and signs × loop stiffness scales × mode trackers; either at every
// point of a sweep. Read from a study file by app/sim/study_file; run by the study engine.

#include <cstdint>
#include <string>
#include <vector>

#include "distribution/force_distribution.hpp"
#include "experiment/sweep_design.hpp"
#include "robots/archi/archi_types.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::experiment {

inline constexpr int kStudyVersion = 1;
/// A study larger than this is a typo (count: 1e9), not a plan: it is refused on load.
inline constexpr std::size_t kMaxStudyCells = 10'000'000;

struct StudyAxis {
  double from = 0.0, to = 0.0;
  int count = 1;
  double at(int i) const {
    return count == 1 ? from : from + (to - from) * static_cast<double>(i) / (count - 1);
  }
};

enum class Distribution { kUniform, kNormal };

/// A relative scale drawn per cell: 1 + U(−spread, spread) or 1 + N(0, spread).
struct ScaleDraw {
  bool enabled = false;
  Distribution distribution = Distribution::kUniform;
  double spread = 0.0;
};

struct StudySpec {
  std::string robot = "archi";
  std::uint64_t seed = 1;
  archi::Pose start = archi::Pose::Zero();
  // Either a grid of goals...
  bool random = false;
  StudyAxis grid_x, grid_y;
  std::vector<double> grid_theta;
  // ...or `random_count` goals drawn in a box, each a reachable pose...
  int random_count = 0;
  double box_x[2] = {0, 0}, box_y[2] = {0, 0}, box_theta[2] = {0, 0};
  // ...or pairs of poses, each move from its own start (`start` unused).
  std::vector<std::pair<archi::Pose, archi::Pose>> pairs;

  std::vector<double> durations;
  std::vector<trajectory::ProfileKind> profiles;
  std::vector<distribution::Strategy> strategies;  ///< in the file's order, no repeats
  std::vector<double> preloads{0.0};               ///< N, two-arm's compression c

  int samples = 1;  ///< plant draws per move case (uncertainty), 1 without
  ScaleDraw mass, inertia, friction;
  ScaleDraw offsets;  ///< encoder offsets: spread in m, drawn per drive

  // DexTAR (durations above are the crossing trajectory's P0 → Pf → P0 time).
  std::vector<double> eta_magnitudes;         ///< N·m, η = sign · magnitude · (−1, 1)
  std::vector<int> eta_signs{1, -1};          ///< +1 is the paper's η = [−2, 2] at magnitude 2
  std::vector<double> stiffness_scales{1.0};  ///< of k_eff; other than 1 needs the compliant loop
  std::vector<std::string> trackers{"coasting"};  ///< "coasting", "velocity"
  std::string loop;  ///< "", "rigid", "compliant" ("": the robot configuration's)

  /// Parameters set per sweep point (sweep:), every cell above run at every point.
  StudySweep sweep;
};

/// The study settings a sweep may set beside the robot configuration's keys, by robot.
/// ARCHI: accel_fraction, the sine-ramp's share of the move spent accelerating (and braking).
inline bool isStudySetting(const std::string& robot, const std::string& key) {
  return robot == "archi" && key == "accel_fraction";
}

}  // namespace nacelle::experiment
