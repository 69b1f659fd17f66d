// SPDX-License-Identifier: GPL-3.0-or-later
// The identification's excitation: periodic, at rest at its start, within the limits, well
// conditioned, and the same for the same seed.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "identification/archi_excitation.hpp"

namespace nacelle::identification {
namespace {

const archi::ArchiModel& nominal() {
  static const archi::ArchiModel m = config::loadArchiModel(config::defaultRobotConfig("archi"));
  return m;
}

const ArchiExcitationDesign& designed() {
  static const ArchiExcitationDesign d = designArchiExcitation(nominal(), {}, 1u);
  return d;
}

TEST(ArchiExcitation, IsWellConditionedAndWithinTheLimits) {
  const auto begin = std::chrono::steady_clock::now();
  const ArchiExcitationDesign& d = designed();
  std::cout << "condition number " << d.condition_number << " in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count()
            << " s\n";
  EXPECT_TRUE(d.feasible) << d.problem;
  EXPECT_LE(d.condition_number, 100.0);
  // Checked apart from the optimiser's own samples, at every control period.
  ArchiExcitationOptions options;
  std::string problem;
  const double violation = excitationViolation(nominal(), d.excitation, options, 10000, &problem);
  EXPECT_LE(violation, 0.0) << problem;
  std::cout << "largest share of a limit " << 1.0 + violation << "\n";
}

TEST(ArchiExcitation, StartsAndEndsAtRestAtItsStartAndRepeats) {
  const ArchiExcitation& e = designed().excitation;
  for (double t : {0.0, e.period, e.duration()}) {
    const trajectory::CartesianSetpoint s = e.at(t);
    EXPECT_LT((s.pose - e.start).norm(), 1e-12) << t;
    EXPECT_LT(s.velocity.norm(), 1e-12) << t;
    EXPECT_LT(s.acceleration.norm(), 1e-12) << t;
  }
  // Just inside the ends: speed and acceleration grow from zero continuously.
  const trajectory::CartesianSetpoint early = e.at(1e-4), late = e.at(e.duration() - 1e-4);
  EXPECT_LT(early.velocity.norm(), 1e-3);
  EXPECT_LT(late.velocity.norm(), 1e-3);
  EXPECT_LT(early.acceleration.norm(), 0.5);
  const trajectory::CartesianSetpoint one = e.at(1.3), two = e.at(1.3 + e.period);
  EXPECT_LT((one.pose - two.pose).norm(), 1e-12);
}

TEST(ArchiExcitation, TheSameSeedGivesTheSameExcitation) {
  // A short design, twice, and one from another seed (which must differ, or the seed is not
  // used at all).
  ArchiExcitationOptions quick;
  quick.starts = 2;
  quick.evaluations = 80;
  const ArchiExcitationDesign one = designArchiExcitation(nominal(), quick, 5u);
  const ArchiExcitationDesign two = designArchiExcitation(nominal(), quick, 5u);
  const ArchiExcitationDesign other = designArchiExcitation(nominal(), quick, 6u);
  EXPECT_EQ(one.excitation.a, two.excitation.a);
  EXPECT_EQ(one.excitation.b, two.excitation.b);
  EXPECT_NE(one.excitation.a, other.excitation.a);
}

}  // namespace
}  // namespace nacelle::identification
