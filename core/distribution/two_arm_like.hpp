// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// "Two-arm like" distribution (paper section III.1, eqs. 8–9): the nacelle is held like an
// object by two arms, forces f1 at B12 and f2 at B34, with the squeeze between them set by
// (f1 − f2)·u = c. c = 0 cancels the static compression of the nacelle; c > 0 is a compression
// preload (N) that takes up backlash.

#include "distribution/force_distribution.hpp"

namespace nacelle::distribution {

class TwoArmLike final : public ForceDistribution {
 public:
  explicit TwoArmLike(double preload = 0.0) : preload_(preload) {}

  Strategy strategy() const override { return Strategy::kTwoArmLike; }
  void distribute(const DriveStatics& statics, const Wrench& wrench,
                  DistributionResult& out) const override;

  double preload() const { return preload_; }
  void setPreload(double preload) { preload_ = preload; }

 private:
  double preload_;
};

}  // namespace nacelle::distribution
