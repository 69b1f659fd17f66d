// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The free coefficients of both robots' excitations (trajectory/excitation.hpp), which an
// optimiser moves: every harmonic's but the last, which keeps the series at rest at t = 0.

#include <vector>

#include "trajectory/excitation.hpp"

namespace nacelle::identification {

/// The free coefficients, per coordinate a_1, b_1, …, a_{H−1}, b_{H−1}, into a and b
/// (coordinates × harmonics) whose last harmonic keeps the series at rest at t = 0.
void restingCoefficients(const std::vector<double>& free, int harmonics,
                         trajectory::FourierCoefficients& a, trajectory::FourierCoefficients& b);

}  // namespace nacelle::identification
