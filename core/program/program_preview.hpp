// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Before an ARCHI program moves anything: its whole path checked (reach, strokes, arm
// margins, drive speeds, and the forces of the strategy that will run each step), and the
// drive forces every strategy would need along it, step by step, predicted from the model.
//
// The prediction is the controller's feedforward on the planned path: the inverse dynamics
// W = (M_x + J_mᵀM_qJ_m) ẍ + J_mᵀM_qJ̇_m ẋ plus the identified drive friction mapped through
// J_mᵀ, distributed by each strategy. The feedback corrections are not in it (they are small
// when the tracking error is: tens of µm on the paper's move).

#include <array>
#include <string>
#include <vector>

#include "distribution/force_figures.hpp"
#include "program/program.hpp"
#include "program/program_walk.hpp"
#include "robots/archi/archi_dynamics.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle::program {

struct PreviewOptions {
  /// Margins and sampling of the check (a move is checked at 256–8192 samples, as nacelle-rt
  /// checks a move).
  trajectory::MoveCheckOptions check;
  double preload = 0.0;  ///< two-arm compression preload (N)
  /// The strategy in use when the program starts (a strategy step changes it).
  distribution::Strategy initial_strategy = distribution::Strategy::kMinEuclideanNorm;
  /// The limit "which strategy keeps every step under it" answers for (N); 0: the drives'
  /// force limit (750 N).
  double force_limit = 0.0;
  bool keep_samples = false;  ///< keep the predicted forces over time (the preview plot)
};

/// One strategy's predicted load over a step or the program.
struct StrategyLoad {
  double peak_force = 0.0;  ///< max |F| over drives and time (N)
  double rms_force = 0.0;   ///< over drives and time (N)
  double peak_time = 0.0;   ///< program time of the peak (s)
  int peak_drive = -1;      ///< 0–3, -1 when no sample
  double margin = 0.0;      ///< limit − peak (N)
  bool within = true;       ///< peak ≤ limit

  distribution::ForceFigures<4> figures;  ///< behind the figures above
};

struct StepPreview : StepTiming {
  distribution::Strategy runs_with = distribution::Strategy::kMinEuclideanNorm;
  archi::Pose from = archi::Pose::Zero(), to = archi::Pose::Zero();
  std::array<StrategyLoad, distribution::kStrategyCount> load;  ///< by Strategy
};

struct PreviewSample {
  double time = 0.0;                                                    ///< program time (s)
  std::array<archi::DriveVector, distribution::kStrategyCount> forces;  ///< by Strategy (N)
};

struct ProgramPreview : ProgramVerdict {
  double force_limit = 0.0;  ///< the limit `within` and `margin` use (N)
  /// The passes that differ: a pass that starts where the first did is not listed again (it
  /// is the same), and `duration` still counts every pass.
  std::vector<StepPreview> steps;
  std::array<StrategyLoad, distribution::kStrategyCount> total;  ///< by Strategy
  std::vector<distribution::Strategy> within_limit;  ///< strategies under the limit throughout
  std::vector<PreviewSample> samples;                ///< when keep_samples
};

/// Checks and previews an ARCHI `program` starting at rest at `start`.
ProgramPreview previewArchiProgram(const Program& program, const archi::ArchiDynamics& dynamics,
                                   const archi::Pose& start, const PreviewOptions& options = {});

}  // namespace nacelle::program
