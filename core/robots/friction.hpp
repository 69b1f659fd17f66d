// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The drive friction model shared by the plant (the truth) and the controller (its identified
// copy): viscous plus Coulomb, the Coulomb sign smoothed so an integrator sees a continuous
// force.

#include <cmath>

#include <Eigen/Core>

namespace nacelle::friction {

/// Speed (m/s) over which the Coulomb force changes sign.
inline constexpr double kCoulombSmoothing = 1e-3;

/// sign(v), smoothed over ±kCoulombSmoothing by the cubic u(3 − u²)/2, which meets ±1 with
/// zero slope at |u| = 1 (C¹). A polynomial rather than tanh or u/√(1+u²) because the plant
/// evaluates it at every RK4 stage for every drive, and a division or root costs more than the
/// rest.
/// The same over ±`width` (DexTAR's rad/s).
inline double smoothSign(double velocity, double width) {
  const double u = velocity / width;
  if (u >= 1.0) return 1.0;
  if (u <= -1.0) return -1.0;
  return 0.5 * u * (3.0 - u * u);
}

/// smoothSign of each of four drive speeds: the cubic of the clamped u, which is exactly ±1 at
/// |u| = 1, so the same numbers as the scalar form without its branches.
inline Eigen::Vector4d smoothSign(const Eigen::Vector4d& velocity) {
  const Eigen::Array4d u = (velocity.array() * (1.0 / kCoulombSmoothing)).max(-1.0).min(1.0);
  return (0.5 * u * (3.0 - u * u)).matrix();
}

inline double smoothSign(double velocity) {
  const double u = velocity * (1.0 / kCoulombSmoothing);
  if (u >= 1.0) return 1.0;
  if (u <= -1.0) return -1.0;
  return 0.5 * u * (3.0 - u * u);
}

}  // namespace nacelle::friction
