// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Minimum Euclidean norm distribution (paper eq. 10): F = J_m^{T+} W, the solution with no
// component along the null space.

#include "distribution/force_distribution.hpp"

namespace nacelle::distribution {

class MinEuclideanNorm final : public ForceDistribution {
 public:
  Strategy strategy() const override { return Strategy::kMinEuclideanNorm; }
  void distribute(const DriveStatics& statics, const Wrench& wrench,
                  DistributionResult& out) const override;

  /// J_m^{T+} W (N, 4), without the result bookkeeping.
  static DriveVector forces(const DriveStatics& statics, const Wrench& wrench);
};

}  // namespace nacelle::distribution
