// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The minimum infinity norm drive forces as a linear programme solved by GLPK: the reference
// the closed-form solver is tested and benchmarked against.
//
//   minimise t  subject to  J_mᵀ F = W,  −t ≤ F_k ≤ t  (k = 1..4),  F free, t ≥ 0.

#include "distribution/drive_statics.hpp"

namespace nacelle::testing {

struct LpSolution {
  bool ok = false;
  double max_abs = 0.0;  ///< the optimal t (N)
  archi::DriveVector forces = archi::DriveVector::Zero();
};

/// `exact` uses GLPK's rational-arithmetic simplex after the floating one (slow, exact).
LpSolution lpMinInfinityNorm(const archi::DriveJacobian& jm, const archi::Wrench& wrench,
                             bool exact);

}  // namespace nacelle::testing
