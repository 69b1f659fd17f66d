// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/fourier_series.hpp"

#include <cassert>

namespace nacelle::identification {

void restingCoefficients(const std::vector<double>& free, int harmonics,
                         trajectory::FourierCoefficients& a, trajectory::FourierCoefficients& b) {
  const auto coordinates = static_cast<Eigen::Index>(free.size()) / (2 * (harmonics - 1));
  assert(static_cast<Eigen::Index>(free.size()) == coordinates * 2 * (harmonics - 1));
  a.setZero(coordinates, harmonics);
  b.setZero(coordinates, harmonics);
  std::size_t i = 0;
  for (Eigen::Index k = 0; k < coordinates; ++k) {
    double sum_a = 0.0, sum_hb = 0.0;
    for (int j = 0; j + 1 < harmonics; ++j) {
      a(k, j) = free[i++];
      b(k, j) = free[i++];
      sum_a += a(k, j);
      sum_hb += (j + 1) * b(k, j);
    }
    a(k, harmonics - 1) = -sum_a;
    b(k, harmonics - 1) = -sum_hb / harmonics;
  }
}

}  // namespace nacelle::identification
