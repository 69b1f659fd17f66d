// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a force-distribution strategy needs to know about the current pose of ARCHI.
//
// Statics: J_mᵀ F = W, F the drive forces (N, 4), W the nacelle wrench (N, N, N·m) at C. J_mᵀ
// is 3×4, so its null space is one line: forces along it squeeze or stretch the nacelle and
// move nothing.

#include <Eigen/Core>

#include "robots/archi/archi_kinematics.hpp"
#include "robots/archi/normal_matrix.hpp"

namespace nacelle::distribution {

using archi::DriveJacobian;
using archi::DriveVector;
using archi::Wrench;

/// Built once per pose and shared by every strategy, so the factorisations are paid once per
/// control cycle and each strategy is a few matrix-vector products.
struct DriveStatics {
  DriveJacobian jm;        ///< q̇ = J_m ẋ
  Eigen::Matrix4d jf;      ///< J_f (f1, f2) = (W, (f1 − f2)·u), paper eq. 9
  Eigen::Matrix2d pair12;  ///< K_1
  Eigen::Matrix2d pair34;  ///< K_2
  /// J_mᵀJ_m factorised: J_m^{T+} W = J_m (J_mᵀ J_m)⁻¹ W are the minimum Euclidean norm drive
  /// forces (MinEuclideanNorm::forces). Solved per wrench rather than formed as the 4×3 map:
  /// a strategy needs one product with it a cycle, a third of the map's flops.
  archi::NormalMatrix normal;
  /// The paper's J_e = blockdiag(K_1⁻ᵀ, K_2⁻ᵀ) J_f⁻¹ (4×4): (W, c) ↦ two-arm drive forces.
  Eigen::Matrix4d two_arm_map;
  /// Unit vector spanning ker(J_mᵀ), oriented so that a positive coordinate along it
  /// compresses the nacelle (pushes both joint points toward C).
  DriveVector null_direction;
};

/// Which strategy maps archiStatics builds: a controller applying one strategy needs one.
enum StaticsMaps : unsigned {
  kMinNormMap = 1,  ///< normal (min-2 and min-inf)
  kTwoArmMap = 2,   ///< two_arm_map (two-arm)
  kAllMaps = kMinNormMap | kTwoArmMap,
};

/// Statics at a reachable pose away from pair singularities (y_B ≠ 0). The maps not in `maps`
/// are zero.
/// `normal`, when given, is parts.jmᵀ parts.jm factorised (the controller's velocity estimate
/// factorised it already).
DriveStatics archiStatics(const archi::JacobianParts& parts, unsigned maps = kAllMaps,
                          const archi::NormalMatrix* normal = nullptr);

}  // namespace nacelle::distribution
