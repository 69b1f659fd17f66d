// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/zero_phase_derivatives.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

namespace nacelle::identification {
namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;
};

/// The bilinear transform of the analog second-order Butterworth, prewarped at the cutoff.
Biquad butterworth(double cutoff, double rate) {
  const double k = std::tan(std::numbers::pi * cutoff / rate);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  const double b0 = k * k * norm;
  return {b0, 2.0 * b0, b0, 2.0 * (k * k - 1.0) * norm,
          (1.0 - std::numbers::sqrt2 * k + k * k) * norm};
}

/// One pass over column `c`, forward (step +1) or backward (step −1), in place, starting in the
/// filter's steady state at the first sample it meets (transposed direct form II).
void pass(const Biquad& f, Eigen::MatrixXd& x, Eigen::Index c, bool forward) {
  const Eigen::Index n = x.rows();
  const Eigen::Index first = forward ? 0 : n - 1;
  const double start = x(first, c);
  double z1 = (1.0 - f.b0) * start, z2 = (f.b2 - f.a2) * start;
  for (Eigen::Index k = 0; k < n; ++k) {
    double& v = x(forward ? k : n - 1 - k, c);
    const double in = v;
    const double out = f.b0 * in + z1;
    z1 = f.b1 * in - f.a1 * out + z2;
    z2 = f.b2 * in - f.a2 * out;
    v = out;
  }
}

}  // namespace

Eigen::MatrixXd zeroPhaseLowPass(const Eigen::MatrixXd& samples, double cutoff, double rate) {
  assert(cutoff > 0.0 && cutoff < 0.5 * rate);
  const Biquad f = butterworth(cutoff, rate);
  Eigen::MatrixXd out = samples;
  if (out.rows() == 0) return out;
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    pass(f, out, c, true);
    pass(f, out, c, false);
  }
  return out;
}

void centralDifferences(const Eigen::MatrixXd& samples, double period, Eigen::MatrixXd& first,
                        Eigen::MatrixXd& second) {
  const Eigen::Index n = samples.rows();
  first.setZero(n, samples.cols());
  second.setZero(n, samples.cols());
  if (n < 3) return;
  const auto mid = Eigen::seqN(1, n - 2);
  first(mid, Eigen::all) = (samples.bottomRows(n - 2) - samples.topRows(n - 2)) * (0.5 / period);
  second(mid, Eigen::all) =
      (samples.bottomRows(n - 2) - 2.0 * samples.middleRows(1, n - 2) + samples.topRows(n - 2)) *
      (1.0 / (period * period));
  first.row(0) = first.row(1);
  first.row(n - 1) = first.row(n - 2);
  second.row(0) = second.row(1);
  second.row(n - 1) = second.row(n - 2);
}

}  // namespace nacelle::identification
