// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The periodic excitation both robots' identification runs: per coordinate c a finite Fourier
// series of velocity,
//   ẋ_c(t) = Σ_h a_ch cos(hωt) + b_ch sin(hωt),  h = 1..H,
//   x_c(t) = start_c + Σ_h (a_ch sin(hωt) + b_ch (1 − cos(hωt))) / (hω),
// at rest at the start at t = 0 and after each period: Σ_h a_ch = 0 gives ẋ(0) = 0 and
// Σ_h h b_ch = 0 gives ẍ(0) = 0, so the last harmonic's coefficients follow from the others.

#include <vector>

#include <Eigen/Core>

namespace nacelle::identification {

/// Position, velocity and acceleration of the series (a, b: coordinates × harmonics) at t,
/// added to `position` (which holds the start) and written to `velocity`, `acceleration`.
void addFourierSeries(const Eigen::Ref<const Eigen::MatrixXd>& a,
                      const Eigen::Ref<const Eigen::MatrixXd>& b, double period, double t,
                      Eigen::Ref<Eigen::VectorXd> position, Eigen::Ref<Eigen::VectorXd> velocity,
                      Eigen::Ref<Eigen::VectorXd> acceleration);

/// The free coefficients, per coordinate a_1, b_1, …, a_{H−1}, b_{H−1}, into a and b
/// (coordinates × harmonics) whose last harmonic keeps the series at rest at t = 0.
void restingCoefficients(const std::vector<double>& free, int harmonics, Eigen::MatrixXd& a,
                         Eigen::MatrixXd& b);

}  // namespace nacelle::identification
