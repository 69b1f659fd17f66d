// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One move of the simulated ARCHI on virtual time: the controller of nacelle-rt driving the
// plant through a checked trajectory, every cycle recorded. nacelle-sim's experiments and the
// tests are built on it.

#include <vector>

#include "control/archi_controller.hpp"
#include "plant/archi_plant.hpp"
#include "trajectory/cartesian_move.hpp"

namespace nacelle::experiment {

using archi::DriveVector;
using archi::Pose;

/// One control cycle.
struct MoveSample {
  double time = 0.0;               ///< s since the move started
  Pose desired, estimate, actual;  ///< x_d, x̂ (controller), x (plant truth)
  Pose error;                      ///< x_d − x̂, what the controller sees (m, m, rad)
  Pose velocity, acceleration;     ///< the plant's true ẋ, ẍ
  DriveVector applied;             ///< force commands sent (N)
  DriveVector drive_speed;         ///< true q̇ (m/s)
  /// By Strategy; zero for the strategies not solved (MoveExperimentSettings::all_strategies).
  std::array<DriveVector, distribution::kStrategyCount> strategy_forces;
  DriveVector null_projection;  ///< of the applied forces (N)
  double lambda = 0.0;          ///< null coordinate of the applied forces (N)
};

/// Peak and RMS figures of one run, the paper's table and more.
struct MoveSummary {
  double peak_force = 0.0;  ///< max |F| over drives and time (N)
  DriveVector peak_force_per_drive = DriveVector::Zero();
  double rms_force = 0.0;                                 ///< over drives and time (N)
  DriveVector rms_force_per_drive = DriveVector::Zero();  ///< each over time (N)
  double max_error_x_mm = 0.0, max_error_y_mm = 0.0, max_error_theta_deg = 0.0;
  double max_true_error_xy_mm = 0.0;  ///< against the plant's truth, not the estimate
  double peak_speed = 0.0;            ///< max ‖(ẋ, ẏ)‖ (m/s)
  double peak_rotation_speed = 0.0;   ///< max |θ̇| (rad/s)
  double peak_accel_g = 0.0;          ///< max ‖(ẍ, ÿ)‖ / g
  double peak_drive_speed = 0.0;      ///< max |q̇| (m/s)
  double peak_null_projection = 0.0;  ///< max |λ| (N)
  double final_error_xy_mm = 0.0;     ///< at the end of the settle time
  bool plant_healthy = true;
};

struct MoveRun {
  std::vector<MoveSample> samples;
  MoveSummary summary;
};

struct MoveExperimentSettings {
  distribution::Strategy strategy = distribution::Strategy::kMinEuclideanNorm;
  double settle_time = 0.1;  ///< s recorded after the move ends
  /// Solve every strategy each cycle and record their forces (the comparison); false: only
  /// the applied one, the others recorded as zero (a study cell: the same run, cheaper).
  bool all_strategies = true;
};

/// Runs `move` from rest at its start pose (the plant is placed there exactly) into `run`,
/// reusing its sample buffer: fresh memory costs a page fault per 4 KiB, more than the
/// simulation of those samples.
void runArchiMove(const archi::ArchiModel& nominal, const control::ArchiControlSettings& control,
                  const plant::ArchiPlantSettings& plant, const trajectory::CartesianMove& move,
                  const MoveExperimentSettings& settings, MoveRun& run);

/// As above, into a new MoveRun.
MoveRun runArchiMove(const archi::ArchiModel& nominal, const control::ArchiControlSettings& control,
                     const plant::ArchiPlantSettings& plant, const trajectory::CartesianMove& move,
                     const MoveExperimentSettings& settings);

MoveSummary summarise(const std::vector<MoveSample>& samples);

}  // namespace nacelle::experiment
