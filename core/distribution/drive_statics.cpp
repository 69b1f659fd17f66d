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
  // K_i = [[1, t], [1, −t]], so K_i⁻ᵀ u = ((c + s/t)/2, (c − s/t)/2), u = (c, s).
  const double c = parts.jf(3, 0), sn = parts.jf(3, 1);
  const auto pairForce = [c, sn](double t) {
    const double turn = sn / t;
    return Eigen::Vector2d(0.5 * (c + turn), 0.5 * (c - turn));
  };
  s.null_direction.head<2>() = pairForce(parts.pair12(0, 1));
  s.null_direction.tail<2>() = -pairForce(parts.pair34(0, 1));
  s.null_direction.normalize();

  if (maps & kMinNormMap) s.normal = normal ? *normal : archi::NormalMatrix(parts.jm);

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
