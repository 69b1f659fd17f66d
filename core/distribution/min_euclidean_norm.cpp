// SPDX-License-Identifier: GPL-3.0-or-later
#include "distribution/min_euclidean_norm.hpp"

namespace nacelle::distribution {

DriveVector MinEuclideanNorm::forces(const DriveStatics& statics, const Wrench& wrench) {
  return statics.min_norm_map * wrench;
}

void MinEuclideanNorm::distribute(const DriveStatics& statics, const Wrench& wrench,
                                  DistributionResult& out) const {
  out.forces = forces(statics, wrench);
  completeResult(statics, wrench, out);
}

}  // namespace nacelle::distribution
