// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A self-calibration run of the simulated ARCHI on virtual time: the controller of nacelle-rt
// moves the plant slowly through a set of poses and the drives' readings are recorded at rest
// at each. The controller uses the readings with the nominal (zero) offsets, so the poses it
// reaches are the designed ones seen through the offsets: a few mm off, which the calibration
// does not mind (it never uses the poses, only the readings).

#include <vector>

#include "control/archi_controller.hpp"
#include "plant/archi_plant.hpp"

namespace nacelle::experiment {

using archi::DriveVector;
using archi::Pose;

struct CalibrationRunSettings {
  double max_speed = 0.1;           ///< m/s of the nacelle centre: slow
  double max_rotation_speed = 0.5;  ///< rad/s
  double min_move_time = 0.5;       ///< s, the shortest move
  double settle_time = 0.5;         ///< s at rest after each move before recording
  double record_time = 0.1;         ///< s of readings averaged at each pose
  /// A pose is kept only if, on every drive, the mean reading of the record time's second half
  /// differs from its first half's by at most this (m): at rest, told as a real robot would
  /// tell it (from its readings, not its truth), and blind to noise (the halves average it).
  double max_rest_drift = 2e-6;
  distribution::Strategy strategy = distribution::Strategy::kMinEuclideanNorm;
};

struct CalibrationRecording {
  std::vector<DriveVector> readings;  ///< mean reading at rest at each pose reached (m, 4)
  std::vector<Pose> true_poses;       ///< the plant's truth there, for checking only
  std::vector<int> pose_index;        ///< which of the poses asked for each reading is from
  std::vector<int> refused;           ///< poses whose move the move check refused
  std::vector<int> not_at_rest;       ///< poses reached but not still within max_rest_drift
  double simulated_time = 0.0;        ///< s of virtual time
  double max_rest_speed = 0.0;        ///< m/s, largest true nacelle speed while recording
  bool plant_healthy = true;
};

/// Starts the plant at rest at poses[0] and visits every pose in order with a quintic move,
/// each checked first by the move check (a refused one is skipped).
CalibrationRecording recordArchiCalibration(const archi::ArchiModel& nominal,
                                            const control::ArchiControlSettings& control,
                                            const plant::ArchiPlantSettings& plant,
                                            const std::vector<Pose>& poses,
                                            const CalibrationRunSettings& settings = {});

}  // namespace nacelle::experiment
