// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Base parameters and their weighted least-squares estimate (IDIM-WLS, Gautier & Khalil) of a
// stacked linear model Y θ = b.
//
// Base parameters: column-pivoted QR of Y with each column scaled by its parameter's physical
// size (the nominal value), so that a column reads as the force (N) its parameter contributes.
// A column whose part independent of the columns pivoted before it is below
// `rank_tolerance` × the largest column's norm is not base: the run cannot tell its parameter
// from the others (or does not excite it). Non-base parameters keep their given (nominal)
// value and their contribution is taken off b, so the base estimates are conditional on them.
// Weights: one σ per row group (ARCHI: the x, y and θ equations, each in its own unit), from an
// ordinary fit's residuals; %σ_i = 100 σ_θi / |θ_i| from σ²(WᵀW)⁻¹ of the weighted problem.

#include <vector>

#include <Eigen/Core>

namespace nacelle::identification {

struct BaseLeastSquaresProblem {
  Eigen::MatrixXd regressor;  ///< Y, rows × parameters
  Eigen::VectorXd measured;   ///< b, rows
  Eigen::VectorXi row_group;  ///< each row's group, 0 to group_count − 1
  int group_count = 1;
  Eigen::VectorXd physical_scale;  ///< each parameter's size (its nominal value), > 0
  Eigen::VectorXd fallback;        ///< the value a non-base parameter keeps
  /// 1e-3: a parameter whose own share of the forces is below 0.1 % of the largest column's
  /// is not base.
  double rank_tolerance = 1e-3;
};

struct BaseLeastSquaresSolution {
  std::vector<bool> base;         ///< per parameter
  Eigen::VectorXd value;          ///< identified where base, the fallback elsewhere
  Eigen::VectorXd sigma_percent;  ///< relative standard deviation (%), NaN where not base
  Eigen::VectorXd group_sigma;    ///< residual σ of each row group (weights 1/σ)
  int rank = 0;
  /// Of the base columns scaled to unit norm: how well the run tells them apart.
  double condition_number = 0.0;
  /// RMS of the weighted residual over RMS of the weighted b: how much the model misses.
  double relative_residual = 0.0;
};

BaseLeastSquaresSolution solveBaseParameters(const BaseLeastSquaresProblem& problem);

/// Condition number of `regressor` with its columns scaled to unit norm (∞ if a column is zero
/// or the columns are dependent).
double scaledConditionNumber(const Eigen::MatrixXd& regressor);

}  // namespace nacelle::identification
