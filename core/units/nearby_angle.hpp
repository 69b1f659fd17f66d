// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// cos and sin of an angle a small step from one whose cos and sin are known.
//
// An integrator's stages and a Gauss–Newton step move an angle by a few milliradians from a
// point whose trigonometry was just computed. The angle-addition formulas with the step's own
// cos and sin from their Taylor series cost a fifth of libm's sincos, which was a tenth of a
// simulated ARCHI cycle. Within kNearbyAngleStep the result is within a few ulp of libm's; a
// longer step takes libm.

#include <cmath>

namespace nacelle::units {

/// The longest step (rad) taken by the series.
inline constexpr double kNearbyAngleStep = 0.05;
/// The longest step (rad) taken by the series a term shorter.
inline constexpr double kShortAngleStep = 0.01;

struct CosSin {
  double cos = 1.0;
  double sin = 0.0;
};

/// cos and sin of theta + step, given cos_theta and sin_theta of theta.
inline CosSin cosSinAfterStep(double theta, double cos_theta, double sin_theta, double step) {
  if (!(std::abs(step) <= kNearbyAngleStep)) {
    const double angle = theta + step;
    return {std::cos(angle), std::sin(angle)};
  }
  const double d2 = step * step;
  if (std::abs(step) <= kShortAngleStep) {
    // sin δ to δ⁵ and 1 − cos δ to δ⁶: at δ = 0.01 the first terms left out are 2e-18 and
    // 2.5e-21. An integrator stage's step (θ̇ h ≤ 5 mrad at 2 kHz) waits on this chain, so the
    // polynomials are summed as powers side by side (Estrin) rather than nested (Horner): about
    // a third of the latency, the same few ulp.
    const double d4 = d2 * d2;
    const double sin_step = step * ((1.0 - d2 * (1.0 / 6.0)) + d4 * (1.0 / 120.0));
    const double one_minus_cos = (d2 * 0.5 - d4 * (1.0 / 24.0)) + d4 * d2 * (1.0 / 720.0);
    return {cos_theta - (cos_theta * one_minus_cos + sin_theta * sin_step),
            sin_theta - (sin_theta * one_minus_cos - cos_theta * sin_step)};
  }
  // sin δ to δ⁷ and 1 − cos δ to δ⁸, Horner with the reciprocals folded (a multiply each; a
  // division is as slow as the libm call): at δ = 0.05 the first terms left out are 5e-18 and
  // 3e-20, below the last bit of a result near 1 (1.1e-16). 1 − cos δ is kept apart so that
  // cos θ·cos δ loses nothing to the rounding of cos δ near 1.
  const double sin_step =
      step * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
  const double one_minus_cos =
      d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
  return {cos_theta - (cos_theta * one_minus_cos + sin_theta * sin_step),
          sin_theta - (sin_theta * one_minus_cos - cos_theta * sin_step)};
}

}  // namespace nacelle::units
