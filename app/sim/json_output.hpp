// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Eigen values as JSON arrays, for the --json output of every command.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace nacelle::sim {

/// The coefficients of a vector, or the rows of a matrix as arrays.
template <class Derived>
nlohmann::json toJson(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json a = nlohmann::json::array();
  if constexpr (Derived::ColsAtCompileTime == 1) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(m(i, 0));
  } else {
    for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(toJson(m.row(r).transpose()));
  }
  return a;
}

}  // namespace nacelle::sim
