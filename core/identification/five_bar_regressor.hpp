// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's inverse dynamic model, linear in its parameters (five_bar_parameters.hpp):
//   τ = M_q q̈ + F_v q̇ + F_s sgn q̇ + J_inv⁻ᵀ m_R ẍ = W(q, q̇, q̈) θ,        (paper eq. 28)
// two equations a sample (one per motor). The platform's motion comes from the loop closure
// h(x, q) = 0 (shared/DESIGN.md): A ẋ + B q̇ = 0 and A ẍ + B q̈ + (Ȧẋ + Ḃq̇) = 0, so
//   ẋ = −A⁻¹ B q̇,  ẍ = −A⁻¹ (B q̈ + Ȧẋ + Ḃq̇),  J_inv⁻ᵀ = −Bᵀ A⁻ᵀ,
// and m_R's column is −Bᵀ A⁻ᵀ ẍ. Near the Type 2 singularity (det A → 0) that column grows
// without bound and the model degenerates: such samples must be left out (|δ| below the
// singular zone, fiveBarRegressorRows refuses them).

#include <Eigen/Core>

#include "identification/five_bar_parameters.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::identification {

using FiveBarRegressorRows = Eigen::Matrix<double, 2, kFiveBarParameterCount>;

/// W (2×7, rows in N·m per parameter unit) of one sample: the platform at c (m) in the run's
/// assembly mode, motor angles q (rad), their velocity (rad/s) and acceleration (rad/s²);
/// Coulomb's sign smoothed over ±`coulomb_width` (rad/s). False (w untouched) where
/// |δ| < `min_delta` (the singular zone) or a leg is at a Type 1 singularity.
bool fiveBarRegressorRows(const five_bar::FiveBarKinematics& kinematics, const five_bar::Point& c,
                          const five_bar::Joints& q, const five_bar::Joints& q_dot,
                          const five_bar::Joints& q_ddot, double coulomb_width, double min_delta,
                          FiveBarRegressorRows& w);

/// The joint motion of a platform motion (x, ẋ, ẍ in m, m/s, m/s²) in the model's working
/// mode: q, q̇ = J_inv ẋ, q̈ = −B⁻¹ (A ẍ + Ȧẋ + Ḃq̇). False out of reach.
bool fiveBarJointMotion(const five_bar::FiveBarKinematics& kinematics, const five_bar::Point& x,
                        const five_bar::Point& x_dot, const five_bar::Point& x_ddot,
                        five_bar::Joints& q, five_bar::Joints& q_dot, five_bar::Joints& q_ddot);

}  // namespace nacelle::identification
