// SPDX-License-Identifier: GPL-3.0-or-later
#include "distribution/drive_statics.hpp"

#include <Eigen/LU>

namespace nacelle::distribution {

DriveStatics archiStatics(const archi::JacobianParts& parts, unsigned maps,
                          const archi::NormalMatrix* normal) {
  DriveStatics s;
  s.jm = parts.jm;
  s.jf = parts.jf;
  s.pair12 = parts.pair12;
  s.pair34 = parts.pair34;
  // A pair carries the force f_i at its joint point with drive forces K_i⁻ᵀ f_i (virtual work:
  // Fᵀ K_i v_i = f_i · v_i). Equal and opposite forces +u at B12 and −u at B34 push both joint
  // points toward C and add up to no wrench: that is the null space, oriented as compression.
  const Eigen::Vector2d u = parts.jf.row(3).head<2>().transpose();
  s.null_direction.head<2>() = parts.pair12.transpose().inverse() * u;
  s.null_direction.tail<2>() = -(parts.pair34.transpose().inverse() * u);
  s.null_direction.normalize();

  if (maps & kMinNormMap) {
    const Eigen::Matrix3d normal_inverse =
        normal ? normal->inverse() : archi::NormalMatrix(parts.jm).inverse();
    s.min_norm_map = parts.jm * normal_inverse;
    // Remove the rounding-level null component the normal equations leave near a pair
    // singularity, where J_mᵀJ_m is poorly conditioned: min-2 must have λ = 0.
    s.min_norm_map -= s.null_direction * (s.null_direction.transpose() * s.min_norm_map);
  } else {
    s.min_norm_map.setZero();
  }

  if (maps & kTwoArmMap) {
    // J_f is invertible for d > 0: its only candidate kernel, opposite joint forces along u,
    // has a non-zero squeeze row.
    const Eigen::Matrix4d jf_inverse = parts.jf.inverse();
    s.two_arm_map.topRows<2>() = parts.pair12.transpose().inverse() * jf_inverse.topRows<2>();
    s.two_arm_map.bottomRows<2>() = parts.pair34.transpose().inverse() * jf_inverse.bottomRows<2>();
  } else {
    s.two_arm_map.setZero();
  }
  return s;
}

}  // namespace nacelle::distribution
