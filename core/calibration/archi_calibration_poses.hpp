// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Poses at which to record ARCHI's encoders for self-calibration: inside the workspace, spread
// where the loop closure sees the offsets (y and θ; x along the rail sees nothing), chosen
// greedily for the determinant of the closure's normal matrix (D-optimal), deterministic for a
// seed.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "robots/archi/archi_model.hpp"
#include "robots/archi/archi_types.hpp"

namespace nacelle::calibration {

struct CalibrationPoseOptions {
  int count = 30;               ///< poses wanted
  std::uint64_t seed = 1;       ///< the same seed gives the same poses, on any platform
  int candidates = 3000;        ///< workspace poses drawn to choose from
  double stroke_margin = 0.03;  ///< m inside each stroke end (room for the offsets and a stop)
  /// rad inside the model's arm-angle margins: the poses are reached with offset sensors, so
  /// keep away from where the enable check and move check would refuse them.
  double arm_angle_margin = 0.05;
  /// The θ range used, centred on the model's (rad); 0 keeps the model's whole range.
  double theta_span = 0.0;
};

struct CalibrationPoseSet {
  std::vector<archi::Pose> poses;  ///< sorted by θ, so a run between them turns one way
  /// Singular values (m/m, largest first) of the designed poses' closure rows over the five
  /// combinations the closure can see (offsets in the zero-mean gauge, L, d): the set's promise.
  Eigen::VectorXd singular_values;
  int drawn = 0;  ///< poses drawn to find the candidates (rejection sampling of the workspace)
};

/// Designs `count` poses; fewer (possibly none) when the workspace holds fewer candidates.
CalibrationPoseSet designCalibrationPoses(const archi::ArchiModel& model,
                                          const CalibrationPoseOptions& options = {});

}  // namespace nacelle::calibration
