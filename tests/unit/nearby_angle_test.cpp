// SPDX-License-Identifier: GPL-3.0-or-later
#include "units/nearby_angle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace nacelle {
namespace {

/// The largest difference from libm's cos and sin of θ + δ over 200 000 angles in ±7 rad, the
/// i-th step `step_of(i, rng)`. libm's is of the rounded sum θ + δ: that rounding alone is up to
/// half an ulp of θ.
template <class StepOf>
double worstAgainstLibm(unsigned seed, StepOf step_of) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-7.0, 7.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double theta = angle(rng);
    const double delta = step_of(i, rng);
    const units::CosSin r = units::cosSinAfterStep(theta, std::cos(theta), std::sin(theta), delta);
    const double exact = theta + delta;
    worst = std::max({worst, std::abs(r.cos - std::cos(exact)), std::abs(r.sin - std::sin(exact))});
  }
  return worst;
}

TEST(NearbyAngle, MatchesLibmToAFewUlpOverEveryStepItTakes) {
  std::uniform_real_distribution<double> step(-units::kNearbyAngleStep, units::kNearbyAngleStep);
  // Steps from 1e-12 up to the limit, both signs.
  const double worst = worstAgainstLibm(7, [&step](int i, std::mt19937_64& rng) {
    return i % 4 == 0 ? step(rng) * 1e-9 : step(rng);
  });
  EXPECT_LT(worst, 8e-16);  // about 2 ulp of θ up to 7 rad; a term short would be 1e-13 at 0.05
}

TEST(NearbyAngle, TheShortSeriesMatchesLibmUpToItsLimit) {
  // Steps up to kShortAngleStep take the series a term shorter; near that limit a term fewer
  // again would miss by 8e-13, and the same series at 0.02 by 2.5e-16. Half the steps are at
  // the limit itself.
  std::uniform_real_distribution<double> step(-units::kShortAngleStep, units::kShortAngleStep);
  const double worst = worstAgainstLibm(8, [&step](int i, std::mt19937_64& rng) {
    return i % 2 == 0 ? step(rng) : std::copysign(units::kShortAngleStep, step(rng));
  });
  EXPECT_LT(worst, 8e-16);
}

TEST(NearbyAngle, ALongerStepOrNonFiniteStepIsLibmsOwn) {
  const double theta = 0.7;
  for (const double delta : {0.0500001, -0.3, 2.0, 40.0}) {
    const units::CosSin r = units::cosSinAfterStep(theta, std::cos(theta), std::sin(theta), delta);
    EXPECT_EQ(r.cos, std::cos(theta + delta)) << delta;
    EXPECT_EQ(r.sin, std::sin(theta + delta)) << delta;
  }
  const units::CosSin nan =
      units::cosSinAfterStep(theta, std::cos(theta), std::sin(theta), std::nan(""));
  EXPECT_TRUE(std::isnan(nan.cos) && std::isnan(nan.sin));
}

}  // namespace
}  // namespace nacelle
