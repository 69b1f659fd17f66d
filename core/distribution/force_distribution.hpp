// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One interface for the ways of choosing ARCHI's four drive forces for a nacelle wrench.
// Every solve is exact and allocation-free (fixed-size Eigen only): it runs in the RT cycle.

#include <optional>
#include <string_view>

#include "distribution/drive_statics.hpp"

namespace nacelle::distribution {

enum class Strategy { kTwoArmLike, kMinEuclideanNorm, kMinInfinityNorm };
inline constexpr Strategy kAllStrategies[] = {Strategy::kTwoArmLike, Strategy::kMinEuclideanNorm,
                                              Strategy::kMinInfinityNorm};
inline constexpr int kStrategyCount = 3;

/// Short names used on command lines and in JSON: "two-arm", "min-2", "min-inf".
std::string_view strategyName(Strategy strategy);
std::optional<Strategy> parseStrategy(std::string_view name);

struct DistributionResult {
  DriveVector forces = DriveVector::Zero();  ///< drive forces (N)
  double max_abs = 0.0;                      ///< ‖F‖∞ (N)
  double norm2 = 0.0;                        ///< ‖F‖₂ (N)
  /// Coordinate of F along the unit null direction (N): 0 for min-2, > 0 compresses.
  double lambda = 0.0;
  DriveVector null_projection = DriveVector::Zero();  ///< λ·n, the paper's Fig. 15 (N)
  double residual = 0.0;                              ///< ‖J_mᵀ F − W‖ (N, N·m mixed)
};

class ForceDistribution {
 public:
  virtual ~ForceDistribution() = default;
  virtual Strategy strategy() const = 0;
  /// Drive forces (N, 4) that produce `wrench` (N, N, N·m) at the nacelle centre. RT-safe.
  virtual void distribute(const DriveStatics& statics, const Wrench& wrench,
                          DistributionResult& out) const = 0;
};

/// Fills the norms, λ, the null projection and the residual of `out` from `out.forces`.
void completeResult(const DriveStatics& statics, const Wrench& wrench, DistributionResult& out);

}  // namespace nacelle::distribution
