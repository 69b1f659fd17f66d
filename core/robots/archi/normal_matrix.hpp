// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// J_mᵀJ_m, the 3×3 matrix of ARCHI's normal equations, factorised once for several solves.
//
// The forward kinematics solve it at every Gauss–Newton step, the velocity estimate and the
// min-norm map once a cycle. It is symmetric positive definite wherever J_m has full rank, and
// then its inverse is written out, where Eigen's pivoting LDLT for a 3×3 took ten times the
// instructions (a fifth of a simulated ARCHI cycle). A matrix that is not positive definite (a
// singular pose, NaN) takes Eigen's pivoting LDLT instead, so degenerate poses give what they
// gave before.

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robots/archi/archi_types.hpp"

namespace nacelle::archi {

class NormalMatrix {
 public:
  explicit NormalMatrix(const DriveJacobian& jm) : a_(jm.transpose() * jm) {
    // The adjugate over the determinant: one division, where a factorisation's pivots are a
    // chain of three that every solve waits on. Its leading minors say whether A is positive
    // definite (Sylvester), the condition under which this is as accurate as a Cholesky.
    const double c00 = a_(1, 1) * a_(2, 2) - a_(2, 1) * a_(2, 1);
    const double c01 = a_(2, 1) * a_(2, 0) - a_(1, 0) * a_(2, 2);
    const double c02 = a_(1, 0) * a_(2, 1) - a_(1, 1) * a_(2, 0);
    const double c11 = a_(0, 0) * a_(2, 2) - a_(2, 0) * a_(2, 0);
    const double c12 = a_(1, 0) * a_(2, 0) - a_(0, 0) * a_(2, 1);
    const double c22 = a_(0, 0) * a_(1, 1) - a_(1, 0) * a_(1, 0);
    const double det = a_(0, 0) * c00 + a_(1, 0) * c01 + a_(2, 0) * c02;
    const double inv_det = 1.0 / det;
    inverse_ << c00, c01, c02,  //
        c01, c11, c12,          //
        c02, c12, c22;
    inverse_ *= inv_det;
    positive_ =
        a_(0, 0) > 0.0 && c22 > 0.0 && det > 0.0 && std::isfinite(inv_det) && inverse_.allFinite();
  }

  /// x with J_mᵀJ_m x = b.
  Eigen::Vector3d solve(const Eigen::Vector3d& b) const {
    if (!positive_) return a_.ldlt().solve(b);
    return inverse_ * b;
  }

  /// (J_mᵀJ_m)⁻¹.
  Eigen::Matrix3d inverse() const {
    if (!positive_) {
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(a_);
      Eigen::Matrix3d inv;
      for (int j = 0; j < 3; ++j) inv.col(j) = ldlt.solve(Eigen::Vector3d::Unit(j));
      return inv;
    }
    return inverse_;
  }

  /// False where J_m is rank deficient (or not finite): solve() then pivots.
  bool positiveDefinite() const { return positive_; }

 private:
  Eigen::Matrix3d a_;
  Eigen::Matrix3d inverse_;
  bool positive_;
};

}  // namespace nacelle::archi
