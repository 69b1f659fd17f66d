// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// J_mᵀJ_m, the 3×3 matrix of ARCHI's normal equations, factorised once for several solves.
//
// The forward kinematics solve it at every Gauss–Newton step, the velocity estimate and the
// min-norm forces once a cycle. ARCHI's J_m makes it block diagonal: every row starts with 1 and
// the other two columns sum to zero over the drives (a pair's rows are (1, ±t, σd(s ∓ tc)), σ
// opposite for the two pairs), so J_mᵀJ_m = diag(4, B) with B the 2×2 of (y, θ). Its inverse is
// ¼ and B's adjugate over its determinant: one division, where Eigen's pivoting LDLT of the
// full 3×3 took twenty times the instructions. Where B is not positive definite (a singular
// pose, NaN) the full matrix takes Eigen's pivoting LDLT instead, so degenerate poses give what
// they gave before.

#include <cassert>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robots/archi/archi_types.hpp"

namespace nacelle::archi {

class NormalMatrix {
 public:
  /// That of J_m = 0: not positive definite, solve() gives zero.
  NormalMatrix() : yy_(0.0), yt_(0.0), tt_(0.0), inv_det_(0.0), positive_(false) {}
  /// `jm` is ARCHI's J_m (ArchiKinematics), whose structure the factorisation relies on.
  explicit NormalMatrix(const DriveJacobian& jm) {
    assert(jm.col(0).isOnes() &&
           std::abs(jm.col(1).sum()) <= 1e-9 * (1.0 + jm.col(1).cwiseAbs().sum()) &&
           std::abs(jm.col(2).sum()) <= 1e-9 * (1.0 + jm.col(2).cwiseAbs().sum()) &&
           "not ARCHI's J_m");
    const auto jy = jm.col(1), jt = jm.col(2);
    yy_ = jy.squaredNorm();
    yt_ = jy.dot(jt);
    tt_ = jt.squaredNorm();
    // Sylvester: B is positive definite iff yy > 0 and det > 0, when the adjugate is as
    // accurate as a Cholesky.
    const double det = yy_ * tt_ - yt_ * yt_;
    inv_det_ = 1.0 / det;
    positive_ =
        yy_ > 0.0 && det > 0.0 && std::isfinite(inv_det_) && std::isfinite((yy_ + tt_) * inv_det_);
    if (!positive_) full_ = jm.transpose() * jm;
  }

  /// x with J_mᵀJ_m x = b.
  Eigen::Vector3d solve(const Eigen::Vector3d& b) const {
    if (!positive_) return full_.ldlt().solve(b);
    return {0.25 * b.x(), (tt_ * b.y() - yt_ * b.z()) * inv_det_,
            (yy_ * b.z() - yt_ * b.y()) * inv_det_};
  }

  /// (J_mᵀJ_m)⁻¹.
  Eigen::Matrix3d inverse() const {
    Eigen::Matrix3d inv;
    if (!positive_) {
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(full_);
      for (int j = 0; j < 3; ++j) inv.col(j) = ldlt.solve(Eigen::Vector3d::Unit(j));
      return inv;
    }
    inv << 0.25, 0.0, 0.0,                     //
        0.0, tt_ * inv_det_, -yt_ * inv_det_,  //
        0.0, -yt_ * inv_det_, yy_ * inv_det_;
    return inv;
  }

  /// False where J_m is rank deficient (or not finite): solve() then pivots.
  bool positiveDefinite() const { return positive_; }

 private:
  double yy_, yt_, tt_;  // the (y, θ) block B
  double inv_det_;
  bool positive_;
  // J_mᵀJ_m, formed only for the pivoting fallback (zero otherwise, so that a copy, as
  // DriveStatics makes, never reads indeterminate values).
  Eigen::Matrix3d full_ = Eigen::Matrix3d::Zero();
};

}  // namespace nacelle::archi
