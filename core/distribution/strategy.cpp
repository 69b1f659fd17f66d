// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>

#include "distribution/force_distribution.hpp"

namespace nacelle::distribution {

std::string_view strategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::kTwoArmLike:
      return "two-arm";
    case Strategy::kMinEuclideanNorm:
      return "min-2";
    case Strategy::kMinInfinityNorm:
      return "min-inf";
  }
  return "unknown";
}

std::optional<Strategy> parseStrategy(std::string_view name) {
  for (const Strategy s : kAllStrategies)
    if (strategyName(s) == name) return s;
  return std::nullopt;
}

void completeResult(const DriveStatics& statics, const Wrench& wrench, DistributionResult& out) {
  out.max_abs = out.forces.cwiseAbs().maxCoeff();
  out.norm2 = out.forces.norm();
  out.lambda = statics.null_direction.dot(out.forces);
  out.null_projection = out.lambda * statics.null_direction;
  out.residual = (statics.jm.transpose() * out.forces - wrench).norm();
}

}  // namespace nacelle::distribution
