// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A trajectory program: a sequence of steps (moves, dwells, strategy changes, the DexTAR
// crossing) run one after the other, `repeat` times. Plain data: loaded from YAML
// (config/program_file), checked and previewed (program/program_preview) before it runs.

#include <string>
#include <vector>

#include "distribution/force_distribution.hpp"
#include "robots/archi/archi_types.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::program {

enum class StepKind { kMove, kDwell, kStrategy, kCrossing };

/// "move", "dwell", "strategy", "crossing".
const char* stepName(StepKind kind);

struct Step {
  StepKind kind = StepKind::kDwell;
  /// kMove: the goal (ARCHI x, y, θ in m, m, rad; DexTAR x, y and θ = 0).
  planar::Pose pose = planar::Pose::Zero();
  double duration = 0.0;  ///< kMove: s; kDwell: s
  trajectory::ProfileKind profile = trajectory::ProfileKind::kSineRamp;
  distribution::Strategy strategy = distribution::Strategy::kMinEuclideanNorm;  ///< kStrategy
  double blend = 0.05;                                                          ///< kStrategy: s
};

struct Program {
  std::string robot;  ///< "archi" or "dextar"
  std::vector<Step> steps;
  int repeat = 1;  ///< passes over the steps
};

/// A preview's verdict on a whole program, either robot's.
struct ProgramVerdict {
  bool ok = true;
  int failed_step = 0, failed_pass = 0;  ///< 1-based, 0 when ok
  double failed_time = 0.0;              ///< program time of the first violation (s)
  std::string problem;                   ///< "step 3 (move) at t = 1.204 s: …"
  double duration = 0.0;                 ///< of every pass together (s)

  /// Refused at `step` (1-based) of `pass`, program time `t`, for `what`.
  void refuse(const Program& program, int step, int pass, double t, const std::string& what);
};

}  // namespace nacelle::program
