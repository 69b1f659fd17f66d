// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Minimum infinity norm distribution (paper section III.3, Fig. 6): the drive forces whose
// largest magnitude is smallest, so the drives reach their 750 N limit last.
//
// Every solution is F(λ) = F0 + λ n, F0 the min-2 forces, n the unit null direction (F0 ⟂ n).
// g(λ) = max_k |F0_k + λ n_k| is the upper envelope of the eight lines ±(F0_k + λ n_k): convex,
// piecewise linear and unbounded, so its minimum sits where a rising line crosses a falling
// one. By LP duality the minimum is the highest of those crossings: for drives i, j,
//   +(F0_i + λ n_i) = −(F0_j + λ n_j)  at height |F0_i n_j − F0_j n_i| / (|n_i| + |n_j|)
// (a drive with itself crosses at 0), six pairs. The minimisers are then the λ that keep every
// |F0_k + λ n_k| within that height. (The paper's crossing points, printed λ_ij,2 with the
// opposite sign and λ_ij,1 with its numerator's and denominator's signs slipped, miss the
// optimum; the tests check against an exact LP instead.)
//
// When the minimum is reached on a whole interval of λ, the solver returns its point nearest
// λ = 0, i.e. the least 2-norm minimiser (‖F(λ)‖² = ‖F0‖² + λ²): unique and continuous.

#include "distribution/force_distribution.hpp"

namespace nacelle::distribution {

class MinInfinityNorm final : public ForceDistribution {
 public:
  Strategy strategy() const override { return Strategy::kMinInfinityNorm; }
  void distribute(const DriveStatics& statics, const Wrench& wrench,
                  DistributionResult& out) const override;

  /// The least 2-norm minimiser λ of max_k |f0_k + λ n_k|.
  static double optimalLambda(const DriveVector& f0, const DriveVector& n);
};

}  // namespace nacelle::distribution
