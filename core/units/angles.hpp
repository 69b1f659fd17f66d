// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Degrees for people, radians for the math: the one conversion everything uses.

#include <numbers>

namespace nacelle::units {

inline constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

/// Degrees of an angle in radians.
constexpr double degrees(double radians) {
  return radians * kDegreesPerRadian;
}
/// Radians of an angle in degrees.
constexpr double radians(double degrees) {
  return degrees * kRadiansPerDegree;
}

}  // namespace nacelle::units
