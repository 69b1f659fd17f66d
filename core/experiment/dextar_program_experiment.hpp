// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A DexTAR trajectory program on virtual time: nacelle-rt's controller at its rate driving the
// simulated five-bar (rigid or compliant, as configured) through the steps the preview placed,
// one plant and one controller for the whole program, so each step starts where the last one
// really ended. Per step: what the motors were asked (to set beside the preview's prediction),
// how well the joints and the platform followed, and for a crossing whether it went there and
// back.

#include <string>
#include <vector>

#include "control/five_bar_controller.hpp"
#include "plant/five_bar_plant.hpp"
#include "program/dextar_program_preview.hpp"

namespace nacelle::experiment {

struct DextarStepMeasured {
  int step = 0, pass = 1;
  program::StepKind kind = program::StepKind::kDwell;
  double peak_torque = 0.0;  ///< N·m, largest |τ| the controller asked (before the limit)
  int peak_motor = -1;
  double max_joint_error_deg = 0.0;
  double max_position_error_mm = 0.0;  ///< |x − x_d| of the true platform
  double saturated_ms = 0.0;
  int assembly_mode_changes = 0;  ///< of the true platform during the step
  bool ran = false;
};

/// One control cycle of a program run (when asked to keep them).
struct DextarProgramSample {
  double time = 0.0;  ///< program time (s)
  int step = 0, pass = 1;
  five_bar::Point desired = five_bar::Point::Zero(), actual = five_bar::Point::Zero(),
                  estimate = five_bar::Point::Zero();  ///< m
  five_bar::Joints torque = five_bar::Joints::Zero(),
                   applied = five_bar::Joints::Zero();  ///< N·m, asked and sent
  five_bar::Joints error = five_bar::Joints::Zero();    ///< q − q_d (rad)
  double delta = 0.0;                                   ///< true δ
};

struct DextarProgramRun {
  std::vector<DextarProgramSample> samples;  ///< every cycle, when keep_samples
  /// As the preview's steps; a step the preview lists once for several identical passes
  /// covers all of them (largest peaks and errors, summed saturation and mode changes).
  std::vector<DextarStepMeasured> steps;
  DextarStepMeasured total;  ///< over the whole program (step 0)
  bool completed = false;    ///< every step ran and the plant stayed healthy
  std::string problem;       ///< why not
};

/// Runs the steps of `preview` (of `program`, which it must have passed) from rest at its first
/// step's start in assembly mode +1. Crossing steps follow the paper's crossing trajectory, moves
/// their profile, dwells hold. The mode changes of a crossing step count the true platform's (|δ| >
/// 0.01).
DextarProgramRun runDextarProgram(const five_bar::FiveBarModel& model,
                                  const control::FiveBarControlSettings& control,
                                  const plant::FiveBarPlantParameters& plant,
                                  const program::Program& program,
                                  const program::DextarProgramPreview& preview,
                                  bool keep_samples = false);

}  // namespace nacelle::experiment
