// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's crossing trajectory (paper section 4; shared/DESIGN.md): rest to rest from P0 down a
// straight line to Pf and back, through the Type 2 singular point Ps at t_cross on the way down
// and at T − t_cross on the way back, with zero end-effector acceleration and jerk there (so
// the dynamics need no force along the degenerate direction) and a non-zero crossing speed.
//
// The way down is two degree-6 polynomials of the path parameter s in time, joined at the
// crossing: rest (s, ṡ, s̈) at the ends, and s = s_ps, ṡ = v, s̈ = 0, s⃛ = 0 at the crossing from
// both sides. One polynomial through all nine conditions overshoots; the crossing speed v is
// the freedom that keeps both pieces monotonic, and the one with the least peak acceleration is
// taken. The way back is the way down played backwards; at Pf, at rest, the acceleration is
// continuous and the jerk changes sign.

#include <array>

#include <Eigen/Core>

namespace nacelle::trajectory {

struct PathPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();      ///< m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();      ///< m/s
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();  ///< m/s²
  Eigen::Vector2d jerk = Eigen::Vector2d::Zero();          ///< m/s³
};

class CrossingTrajectory {
 public:
  /// `p0` → `pf` → `p0` in `duration` s, through `singular` (on the segment) at `crossing_time`
  /// (< duration / 2).
  CrossingTrajectory(const Eigen::Vector2d& p0, const Eigen::Vector2d& pf,
                     const Eigen::Vector2d& singular, double crossing_time, double duration);

  PathPoint at(double t) const;
  double duration() const { return duration_; }
  double crossingTime() const { return crossing_time_; }
  /// The path parameter runs from 0 at P0 to 1 at Pf monotonically (checked on construction).
  bool monotonic() const { return monotonic_; }

  /// The paper's scenario: P0 = (0, 0.15), Pf = (0, 0.02), crossings at 0.3 s and 0.5 s, 0.8 s.
  static CrossingTrajectory paper(const Eigen::Vector2d& singular);

 private:
  Eigen::Vector2d p0_, direction_;  // position = p0 + s(t)·(pf − p0)
  double crossing_time_, duration_;
  /// s on the way down: piece 0 on [0, t_cross], piece 1 on [t_cross, T/2], each a
  /// polynomial Σ c_k u^k of its normalised time u ∈ [0, 1].
  Eigen::Matrix<double, 7, 1> pieces_[2];
  bool monotonic_ = false;
  std::array<double, 2> lengths_{};                       ///< of the pieces (s)
  std::array<std::array<double, 4>, 2> length_powers_{};  ///< lengths_^order, order 0–3
  /// s and its first three derivatives on the way down at τ.
  void sAt(double tau_down, std::array<double, 4>& s) const;
};

}  // namespace nacelle::trajectory
