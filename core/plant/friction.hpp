#pragma once
// The drive friction model shared by the plant (the truth) and the controller (its identified
// copy): viscous plus Coulomb, the Coulomb sign smoothed so an integrator sees a continuous
// force.

#include <cmath>

namespace nacelle::plant {

/// Speed (m/s) over which the Coulomb force changes sign.
inline constexpr double kCoulombSmoothing = 1e-3;

/// sign(v), smoothed over ±kCoulombSmoothing; algebraic rather than tanh because the plant
/// evaluates it 36 times a control cycle.
inline double smoothSign(double velocity) {
  const double u = velocity / kCoulombSmoothing;
  return u / std::sqrt(1.0 + u * u);
}

}  // namespace nacelle::plant
