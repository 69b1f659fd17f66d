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
  archi::Pose pose = archi::Pose::Zero();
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

}  // namespace nacelle::program
