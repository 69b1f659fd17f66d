// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/crossing_trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/LU>

namespace nacelle::trajectory {
namespace {

/// Row of the k-th derivative of [1, τ, …, τ⁶] at τ.
Eigen::Matrix<double, 1, 7> derivativeRow(double tau, int order) {
  Eigen::Matrix<double, 1, 7> row = Eigen::Matrix<double, 1, 7>::Zero();
  for (int k = order; k < 7; ++k) {
    double factor = 1.0;
    for (int j = 0; j < order; ++j) factor *= static_cast<double>(k - j);
    double power = 1.0;
    for (int j = 0; j < k - order; ++j) power *= tau;
    row[k] = factor * power;
  }
  return row;
}

/// The conditions on a degree-6 piece in u = τ/length ∈ [0, 1] from (s0, v0, 0) to
/// (s1, v1, 0), with zero jerk at the end (`crossing_at_end`) or at the start. Normalised time
/// keeps the system well conditioned (τ⁶ would be 1e-6 for a 0.1 s piece). The matrix does
/// not depend on the piece's values: one factorisation serves every crossing speed tried.
Eigen::Matrix<double, 7, 7> pieceConditions(bool crossing_at_end) {
  Eigen::Matrix<double, 7, 7> m;
  m.row(0) = derivativeRow(0.0, 0);
  m.row(1) = derivativeRow(0.0, 1);
  m.row(2) = derivativeRow(0.0, 2);
  m.row(3) = derivativeRow(1.0, 0);
  m.row(4) = derivativeRow(1.0, 1);
  m.row(5) = derivativeRow(1.0, 2);
  m.row(6) = derivativeRow(crossing_at_end ? 1.0 : 0.0, 3);
  return m;
}

/// The piece's coefficients from the factorised conditions.
Eigen::Matrix<double, 7, 1> piece(const Eigen::PartialPivLU<Eigen::Matrix<double, 7, 7>>& lu,
                                  double length, double s0, double v0, double s1, double v1) {
  Eigen::Matrix<double, 7, 1> b;
  b << s0, v0 * length, 0.0, s1, v1 * length, 0.0, 0.0;  // ds/du = ds/dτ · length
  return lu.solve(b);
}

}  // namespace

CrossingTrajectory::CrossingTrajectory(const Eigen::Vector2d& p0, const Eigen::Vector2d& pf,
                                       const Eigen::Vector2d& singular, double crossing_time,
                                       double duration)
    : p0_(p0), direction_(pf - p0), crossing_time_(crossing_time), duration_(duration) {
  const double half = 0.5 * duration;
  lengths_ = {crossing_time_, 0.5 * duration_ - crossing_time_};
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t order = 0; order < 4; ++order)
      length_powers_[i][order] = std::pow(lengths_[i], static_cast<int>(order));
  const double s_cross = (singular - p0).dot(direction_) / direction_.squaredNorm();
  const double before = crossing_time, after = half - crossing_time;
  // Try crossing speeds around the mean speeds of the two pieces; keep the monotonic profile
  // with the least peak acceleration.
  const double mean = 0.5 * (s_cross / before + (1.0 - s_cross) / after);
  // Every speed is checked at the same 201 instants of each piece: the rows of the derivatives
  // there, their time scales and the conditions' factorisations are the same for all 300
  // speeds, so they are computed once (the very same numbers evaluate() would compute each
  // time, so the chosen profile is bit for bit the one a plain loop chooses).
  constexpr int kSamples = 200;
  using Row = Eigen::Matrix<double, 1, 7>;
  std::array<Row, kSamples + 1> rows_a1, rows_a2, rows_b1, rows_b2;
  for (int k = 0; k <= kSamples; ++k) {
    const double ta = before * k / 200.0, tb = after * k / 200.0;
    rows_a1[static_cast<std::size_t>(k)] = derivativeRow(ta / before, 1);
    rows_a2[static_cast<std::size_t>(k)] = derivativeRow(ta / before, 2);
    rows_b1[static_cast<std::size_t>(k)] = derivativeRow(tb / after, 1);
    rows_b2[static_cast<std::size_t>(k)] = derivativeRow(tb / after, 2);
  }
  const double scale_a1 = std::pow(before, 1), scale_a2 = std::pow(before, 2);
  const double scale_b1 = std::pow(after, 1), scale_b2 = std::pow(after, 2);
  const Eigen::PartialPivLU<Eigen::Matrix<double, 7, 7>> lu_a(pieceConditions(true));
  const Eigen::PartialPivLU<Eigen::Matrix<double, 7, 7>> lu_b(pieceConditions(false));
  double best_peak = 0.0;
  for (int n = 1; n <= 300; ++n) {
    const double v = mean * 3.0 * n / 300.0;
    const Eigen::Matrix<double, 7, 1> a = piece(lu_a, before, 0.0, 0.0, s_cross, v);
    const Eigen::Matrix<double, 7, 1> b = piece(lu_b, after, s_cross, v, 1.0, 0.0);
    bool monotonic = true;
    double peak = 0.0;
    // Once a monotonic profile is kept, a speed whose peak has reached that profile's can no
    // longer be chosen, whatever its remaining samples: they are skipped.
    for (std::size_t k = 0; k <= kSamples && monotonic && !(monotonic_ && peak >= best_peak); ++k) {
      monotonic = rows_a1[k].dot(a) / scale_a1 >= -1e-12 && rows_b1[k].dot(b) / scale_b1 >= -1e-12;
      peak = std::max(
          {peak, std::abs(rows_a2[k].dot(a) / scale_a2), std::abs(rows_b2[k].dot(b) / scale_b2)});
    }
    if (monotonic && (!monotonic_ || peak < best_peak)) {
      monotonic_ = true;
      best_peak = peak;
      pieces_[0] = a;
      pieces_[1] = b;
    }
  }
}

void CrossingTrajectory::sAt(double tau_down, std::array<double, 4>& s) const {
  // The four orders share the piece, its normalised time and the powers of it: derivativeRow's
  // rows built from one table of u^j (the same products in the same order, so the same numbers
  // as four calls), divided by the piece's length^order computed once at construction.
  const int index = tau_down <= crossing_time_ ? 0 : 1;
  const double u =
      index == 0 ? tau_down / crossing_time_ : (tau_down - crossing_time_) / lengths_[1];
  std::array<double, 7> power;
  power[0] = 1.0;
  for (std::size_t j = 1; j < power.size(); ++j) power[j] = power[j - 1] * u;
  for (int order = 0; order < 4; ++order) {
    Eigen::Matrix<double, 1, 7> row = Eigen::Matrix<double, 1, 7>::Zero();
    for (int k = order; k < 7; ++k) {
      double factor = 1.0;
      for (int j = 0; j < order; ++j) factor *= static_cast<double>(k - j);
      row[k] = factor * power[static_cast<std::size_t>(k - order)];
    }
    s[static_cast<std::size_t>(order)] =
        row.dot(pieces_[index]) /
        length_powers_[static_cast<std::size_t>(index)][static_cast<std::size_t>(order)];
  }
}

PathPoint CrossingTrajectory::at(double t) const {
  const double half = 0.5 * duration_;
  PathPoint p;
  if (t <= 0.0 || t >= duration_) {
    p.position = p0_;
    return p;
  }
  // The way back is the way down backwards: s(t) = s_down(T − t), odd derivatives change sign.
  const bool back = t > half;
  const double tau = back ? duration_ - t : t;
  const double sign = back ? -1.0 : 1.0;
  std::array<double, 4> s;
  sAt(tau, s);
  p.position = p0_ + s[0] * direction_;
  p.velocity = sign * s[1] * direction_;
  p.acceleration = s[2] * direction_;
  p.jerk = sign * s[3] * direction_;
  return p;
}

CrossingTrajectory CrossingTrajectory::paper(const Eigen::Vector2d& singular) {
  return {Eigen::Vector2d(0.0, 0.15), Eigen::Vector2d(0.0, 0.02), singular, 0.3, 0.8};
}

}  // namespace nacelle::trajectory
