// SPDX-License-Identifier: GPL-3.0-or-later
#include "distribution/min_infinity_norm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "distribution/min_euclidean_norm.hpp"

namespace nacelle::distribution {
namespace {

double envelope(const DriveVector& f0, const DriveVector& n, double lambda) {
  return (f0 + lambda * n).cwiseAbs().maxCoeff();
}

}  // namespace

double MinInfinityNorm::optimalLambda(const DriveVector& f0, const DriveVector& n) {
  std::array<double, 17> candidates;
  int count = 0;
  candidates[count++] = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (n[i] != 0.0) candidates[count++] = -f0[i] / n[i];
    for (int j = i + 1; j < 4; ++j) {
      if (n[i] != n[j]) candidates[count++] = (f0[j] - f0[i]) / (n[i] - n[j]);
      if (n[i] != -n[j]) candidates[count++] = -(f0[i] + f0[j]) / (n[i] + n[j]);
    }
  }

  // Each candidate's envelope once, for the optimum and then its interval.
  std::array<double, 17> envelopes;
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < count; ++c) {
    envelopes[static_cast<std::size_t>(c)] = envelope(f0, n, candidates[c]);
    best = std::min(best, envelopes[static_cast<std::size_t>(c)]);
  }

  // The minimisers form an interval [lo, hi] whose ends are candidates; take the point of it
  // nearest 0. Candidates within rounding of the optimum count as minimisers.
  const double tolerance = 1e-12 * std::max(best, f0.cwiseAbs().maxCoeff()) + 1e-300;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int c = 0; c < count; ++c) {
    if (envelopes[static_cast<std::size_t>(c)] <= best + tolerance) {
      lo = std::min(lo, candidates[c]);
      hi = std::max(hi, candidates[c]);
    }
  }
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
