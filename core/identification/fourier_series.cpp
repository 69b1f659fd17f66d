// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/fourier_series.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

namespace nacelle::identification {

void addFourierSeries(const Eigen::Ref<const Eigen::MatrixXd>& a,
                      const Eigen::Ref<const Eigen::MatrixXd>& b, double period, double t,
                      Eigen::Ref<Eigen::VectorXd> position, Eigen::Ref<Eigen::VectorXd> velocity,
                      Eigen::Ref<Eigen::VectorXd> acceleration) {
  velocity.setZero();
  acceleration.setZero();
  const double omega = 2.0 * std::numbers::pi / period;
  for (Eigen::Index h = 1; h <= a.cols(); ++h) {
    const double w = static_cast<double>(h) * omega, c = std::cos(w * t), s = std::sin(w * t);
    for (Eigen::Index k = 0; k < a.rows(); ++k) {
      const double ak = a(k, h - 1), bk = b(k, h - 1);
      position[k] += (ak * s + bk * (1.0 - c)) / w;
      velocity[k] += ak * c + bk * s;
      acceleration[k] += w * (bk * c - ak * s);
    }
  }
}

void restingCoefficients(const std::vector<double>& free, int harmonics, Eigen::MatrixXd& a,
                         Eigen::MatrixXd& b) {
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
