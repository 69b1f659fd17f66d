// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Before a DexTAR program moves anything: every move checked as nacelle-rt checks it (reach,
// Type 1 margin, the singular zone, the assembly mode, 90 % of the torque limit by the general
// model's inverse dynamics), the crossing steps placed (they start at P0 and return there in
// the same mode), and the largest motor torque each step asks, predicted from that model (the
// crossing: from the controller's multi-model law along it).

#include <string>
#include <vector>

#include "control/five_bar_controller.hpp"
#include "program/program.hpp"
#include "program/program_walk.hpp"
#include "trajectory/five_bar_move_check.hpp"

namespace nacelle::program {

struct DextarStepPreview : StepTiming {
  five_bar::Point from = five_bar::Point::Zero(), to = five_bar::Point::Zero();
  /// N·m: a move's by the general model's inverse dynamics; the crossing's by the controller's
  /// multi-model law (τ* in the zone) along the crossing followed exactly.
  double peak_torque = 0.0;
  int peak_motor = -1;  ///< 0, 1; -1 none
};

struct DextarProgramPreview : ProgramVerdict {
  double torque_limit = 0.0;  ///< N·m
  std::vector<DextarStepPreview> steps;
  double peak_torque = 0.0;  ///< over every move (N·m)
  int peak_motor = -1;
  double margin = 0.0;  ///< torque_limit − peak_torque
};

/// The crossing's start and end: P0 of the paper's scenario (m).
inline const five_bar::Point kCrossingStart(0.0, 0.15);
inline constexpr double kCrossingDuration = 0.8;  ///< s

/// Checks and previews a DexTAR `program` from rest at `start` in assembly mode `mode` (±1).
DextarProgramPreview previewDextarProgram(const Program& program,
                                          const control::FiveBarController& controller,
                                          const five_bar::Point& start, int mode,
                                          const trajectory::FiveBarCheckLimits& limits);

}  // namespace nacelle::program
