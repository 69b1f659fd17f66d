// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/base_least_squares.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "linear_algebra/dense_decompositions.hpp"

namespace nacelle::identification {

double scaledConditionNumber(const Eigen::MatrixXd& regressor) {
  const Eigen::VectorXd norms = regressor.colwise().norm();
  if (regressor.cols() == 0 || !(norms.minCoeff() > 0.0))
    return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd scaled = regressor * norms.cwiseInverse().asDiagonal();
  // The singular values of R (cols × cols) are those of the tall matrix: an SVD of a 14 × 14
  // instead of thousands of rows.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(scaled);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(regressor.cols()).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(r);
  const Eigen::VectorXd s = svd.singularValues();
  const double smallest = s[s.size() - 1];
  return smallest > 0.0 ? s[0] / smallest : std::numeric_limits<double>::infinity();
}

BaseLeastSquaresSolution solveBaseParameters(const BaseLeastSquaresProblem& p) {
  const Eigen::Index rows = p.regressor.rows(), count = p.regressor.cols();
  assert(p.measured.size() == rows && p.row_group.size() == rows);
  assert(p.physical_scale.size() == count && p.fallback.size() == count);
  BaseLeastSquaresSolution out;
  out.base.assign(static_cast<std::size_t>(count), false);
  out.value = p.fallback;
  out.sigma_percent.setConstant(count, std::numeric_limits<double>::quiet_NaN());
  out.group_sigma.setZero(p.group_count);

  // Which parameters the run sees.
  const Eigen::MatrixXd physical = p.regressor * p.physical_scale.asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivoted(physical);
  pivoted.setThreshold(p.rank_tolerance);
  out.rank = static_cast<int>(pivoted.rank());
  std::vector<Eigen::Index> base;
  for (int k = 0; k < out.rank; ++k) base.push_back(pivoted.colsPermutation().indices()[k]);
  std::sort(base.begin(), base.end());
  std::vector<Eigen::Index> others;
  for (Eigen::Index j = 0; j < count; ++j)
    if (std::find(base.begin(), base.end(), j) == base.end()) others.push_back(j);
  for (Eigen::Index j : base) out.base[static_cast<std::size_t>(j)] = true;
  if (base.empty()) return out;

  const Eigen::MatrixXd y = p.regressor(Eigen::all, base);
  Eigen::VectorXd b = p.measured;
  if (!others.empty()) b -= p.regressor(Eigen::all, others) * p.fallback(others);
  out.condition_number = scaledConditionNumber(y);

  // Ordinary least squares first, for each group's residual σ.
  const Eigen::VectorXd ordinary = y.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd residual = b - y * ordinary;
  const auto dof = static_cast<double>(base.size());
  Eigen::VectorXd weight(rows);
  for (int g = 0; g < p.group_count; ++g) {
    double squares = 0.0, measured = 0.0;
    Eigen::Index n = 0;
    for (Eigen::Index r = 0; r < rows; ++r)
      if (p.row_group[r] == g) {
        squares += residual[r] * residual[r];
        measured += b[r] * b[r];
        ++n;
      }
    // Each group's share of the degrees of freedom; a floor far below any sensor so that
    // noise-free data (a test's) weighs finitely.
    const double share = std::max(1.0, static_cast<double>(n) - dof / p.group_count);
    const double floor =
        1e-12 * std::sqrt(measured / static_cast<double>(std::max<Eigen::Index>(n, 1))) + 1e-300;
    out.group_sigma[g] = std::max(std::sqrt(squares / share), floor);
  }
  for (Eigen::Index r = 0; r < rows; ++r) weight[r] = 1.0 / out.group_sigma[p.row_group[r]];

  const Eigen::MatrixXd yw = weight.asDiagonal() * y;
  const Eigen::VectorXd bw = weight.asDiagonal() * b;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> weighted(yw);
  const Eigen::VectorXd theta = weighted.solve(bw);
  const Eigen::VectorXd rw = bw - yw * theta;
  const double sigma2 = rw.squaredNorm() / std::max(1.0, static_cast<double>(rows) - dof);
  out.relative_residual = rw.norm() / std::max(bw.norm(), 1e-300);
  // σ²(WᵀW)⁻¹ through R: (WᵀW)⁻¹ = P R⁻¹ R⁻ᵀ Pᵀ.
  const Eigen::Index n = static_cast<Eigen::Index>(base.size());
  const Eigen::MatrixXd r = weighted.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inverse =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::VectorXd variance_pivoted = sigma2 * r_inverse.rowwise().squaredNorm();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index j = weighted.colsPermutation().indices()[k];  // R's column k is y's j
    const Eigen::Index parameter = base[static_cast<std::size_t>(j)];
    out.value[parameter] = theta[j];
    out.sigma_percent[parameter] = 100.0 * std::sqrt(variance_pivoted[k]) / std::abs(theta[j]);
  }
  return out;
}

}  // namespace nacelle::identification
