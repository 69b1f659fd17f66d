// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/excitation.hpp"

#include <cmath>
#include <numbers>

namespace nacelle::trajectory {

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

const char* seriesProblem(const FourierCoefficients& a, const FourierCoefficients& b, double period,
                          int periods) {
  if (a.cols() < 1 || a.cols() > kMaxHarmonics || b.cols() != a.cols() || b.rows() != a.rows())
    return "an excitation needs 1 to 8 harmonics, as many of a as of b";
  if (!a.allFinite() || !b.allFinite()) return "a coefficient is NaN or infinite";
  if (!std::isfinite(period) || period < 0.5 || period > 60.0)
    return "the period must be 0.5 to 60 s";
  if (periods < 1 || periods > 100) return "the periods must be 1 to 100";
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    double sum_hb = 0.0;
    for (Eigen::Index h = 0; h < b.cols(); ++h) sum_hb += static_cast<double>(h + 1) * b(k, h);
    if (std::abs(a.row(k).sum()) > 1e-9 * scale)
      return "the series does not start at rest (the sum of a coordinate's a is not 0)";
    if (std::abs(sum_hb) > 1e-9 * scale * static_cast<double>(b.cols()))
      return "the series does not start at rest in acceleration (a coordinate's sum of h b_h is "
             "not 0)";
  }
  return nullptr;
}

CartesianSetpoint CartesianExcitation::at(double t) const {
  CartesianSetpoint s;
  s.pose = start;
  if (t > 0.0 && t < duration())
    addFourierSeries(a, b, period, t, s.pose, s.velocity, s.acceleration);
  return s;
}

control::FiveBarDesired FiveBarExcitation::at(double t) const {
  control::FiveBarDesired d;
  d.position = start;
  if (t > 0.0 && t < duration())
    addFourierSeries(a, b, period, t, d.position, d.velocity, d.acceleration);
  return d;
}

}  // namespace nacelle::trajectory
