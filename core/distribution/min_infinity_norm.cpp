// SPDX-License-Identifier: GPL-3.0-or-later
#include "distribution/min_infinity_norm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "distribution/min_euclidean_norm.hpp"

namespace nacelle::distribution {

double MinInfinityNorm::optimalLambda(const DriveVector& f0, const DriveVector& n) {
  // The optimum's value: the highest crossing of a rising line with a falling one. Lines k+ and
  // l− cross at |f0_k n_l − f0_l n_k| / (|n_k| + |n_l|) (k = l: 0), kept as a fraction so that
  // the six pairs cost one division.
  // (A pair with span 0 has rise 0 and never wins: 0 > top·0 is false.)
  const DriveVector size = n.cwiseAbs();
  double top = 0.0, bottom = 1.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      const double span = size[i] + size[j];
      const double rise = std::abs(f0[i] * n[j] - f0[j] * n[i]);
      if (rise * bottom > top * span) {
        top = rise;
        bottom = span;
      }
    }
  }
  const double best = top / bottom;

  // The minimisers: every λ that keeps each |f0_k + λ n_k| within the optimum, an interval;
  // its point nearest 0. Rounding can leave a one-point interval's ends a few ulp crossed.
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    if (n[k] == 0.0) continue;
    const double inv = 1.0 / n[k];
    const double a = (-best - f0[k]) * inv, b = (best - f0[k]) * inv;
    lo = std::max(lo, std::min(a, b));
    hi = std::min(hi, std::max(a, b));
  }
  if (!(lo <= hi)) return 0.5 * (lo + hi);
  return std::clamp(0.0, lo, hi);
}

void MinInfinityNorm::distribute(const DriveStatics& statics, const Wrench& wrench,
                                 DistributionResult& out) const {
  const DriveVector f0 = MinEuclideanNorm::forces(statics, wrench);
  const double lambda = optimalLambda(f0, statics.null_direction);
  out.forces = f0 + lambda * statics.null_direction;
  completeResult(statics, wrench, out);
}

}  // namespace nacelle::distribution
