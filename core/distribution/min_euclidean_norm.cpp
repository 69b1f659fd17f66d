// SPDX-License-Identifier: GPL-3.0-or-later
#include "distribution/min_euclidean_norm.hpp"

namespace nacelle::distribution {

DriveVector MinEuclideanNorm::forces(const DriveStatics& statics, const Wrench& wrench) {
  DriveVector f = statics.jm * statics.normal.solve(wrench);
  // Remove the rounding-level null component the normal equations leave near a pair
  // singularity, where J_mᵀJ_m is poorly conditioned: min-2 must have λ = 0.
  f -= statics.null_direction * statics.null_direction.dot(f);
  return f;
}

void MinEuclideanNorm::distribute(const DriveStatics& statics, const Wrench& wrench,
                                  DistributionResult& out) const {
  out.forces = forces(statics, wrench);
  completeResult(statics, wrench, out);
}

}  // namespace nacelle::distribution
