// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The constant description of one ARCHI parallel sub-mechanism: geometry, drive limits, masses.
// Filled by the config loader (rt/config) from resources/robots/archi.yaml; never changed by
// an algorithm.

#include <algorithm>
#include <array>
#include <numbers>

namespace nacelle::archi {

inline constexpr int kDriveCount = 4;
inline constexpr int kDofCount = 3;

/// Limits of one linear drive along the rail (x axis of the base frame).
struct DriveLimits {
  double stroke_min = 0.0;  ///< lowest carriage position (m)
  double stroke_max = 0.0;  ///< highest carriage position (m)
  double max_speed = 0.0;   ///< m/s
  double max_force = 0.0;   ///< N
};

struct ArchiModel {
  double arm_length = 0.0;          ///< L: length of each of the four arms (m)
  double nacelle_half_width = 0.0;  ///< d: distance from C to each joint point B12, B34 (m)
  std::array<DriveLimits, kDriveCount> drives{};

  double carriage_mass = 0.0;     ///< kg, each drive's moving part
  double viscous_friction = 0.0;  ///< N·s/m, each drive
  double coulomb_friction = 0.0;  ///< N, each drive
  double nacelle_mass = 0.0;      ///< kg
  double nacelle_inertia = 0.0;   ///< kg·m² about C
  double arm_mass = 0.0;          ///< kg, each arm

  /// Pair singularity margins, as the angle of an arm from its rail (rad). An arm flat on the
  /// rail (|y| → 0) loses control of y; an arm standing vertical (|y| → L) brings the pair's
  /// carriages together and the Jacobian blows up.
  double min_arm_angle = 0.0;
  double max_arm_angle = 0.0;
  /// Range of the nacelle's orientation θ (rad). The kinematics repeat every turn, so without
  /// it a jog could wind the nacelle through turns (and cables with it) and 90 typed for
  /// degrees would be a reachable 90 rad.
  double min_theta = -std::numbers::pi;
  double max_theta = std::numbers::pi;
  /// Side of the rails the nacelle works on: -1 below (y < 0, as in the paper), +1 above.
  int working_side = -1;
};

/// The force limit of the strongest drive (N): what a move's forces and margins are held to.
inline double maxDriveForce(const ArchiModel& model) {
  double limit = 0.0;
  for (const DriveLimits& d : model.drives) limit = std::max(limit, d.max_force);
  return limit;
}

}  // namespace nacelle::archi
