// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's inverse dynamic model, linear in its parameters (archi_parameters.hpp), projected on
// the nacelle's motion:
//   J_mᵀ F = M_x ẍ + J_mᵀ (M_q q̈ + F_v q̇ + F_c sgn q̇) = Y(x, ẋ, ẍ) θ,
// three equations a sample (x, y, θ). F, the four drive forces, also hold an internal force
// along the null space of J_mᵀ that no motion shows; J_mᵀ removes it, so it is not fitted as
// dynamics. q̇ = J_m ẋ and q̈ = J_m ẍ + J̇_m ẋ come from the nacelle's motion, so the drive
// motions are consistent with one rigid nacelle.

#include <Eigen/Core>

#include "identification/archi_parameters.hpp"
#include "robots/archi/archi_dynamics.hpp"

namespace nacelle::identification {

using ArchiRegressorRows = Eigen::Matrix<double, 3, kArchiParameterCount>;

class ArchiRegressor {
 public:
  /// Only `model`'s geometry is used.
  explicit ArchiRegressor(const archi::ArchiModel& model) : dynamics_(model) {}

  /// Y (3×14) and J_mᵀ F (N, N, N·m) of one sample: pose (m, m, rad), its velocity and
  /// acceleration, and the drive forces (N, 4). False (rows untouched) at an unreachable pose.
  bool rows(const archi::Pose& pose, const archi::Pose& velocity, const archi::Pose& acceleration,
            ArchiRegressorRows& y) const;
  bool rows(const archi::Pose& pose, const archi::Pose& velocity, const archi::Pose& acceleration,
            const archi::DriveVector& force, ArchiRegressorRows& y, Eigen::Vector3d& wrench) const;

 private:
  archi::ArchiDynamics dynamics_;
};

}  // namespace nacelle::identification
