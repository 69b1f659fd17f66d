// SPDX-License-Identifier: GPL-3.0-or-later
// The simulated DexTAR: energy conserved without friction, the loop kept closed, friction
// bringing it to rest, torque saturation, and a free pass through the Type 2 singularity.
#include <gtest/gtest.h>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "plant/five_bar_plant.hpp"

namespace nacelle::plant {
namespace {

using five_bar::Joints;
using five_bar::Point;

const five_bar::FiveBarModel& dextar() {
  static const five_bar::FiveBarModel m =
      config::loadFiveBarModel(config::defaultRobotConfig("dextar"));
  return m;
}

/// The paper's parameters without friction, for energy bookkeeping.
FiveBarPlantParameters frictionless() {
  FiveBarPlantParameters p;
  p.coulomb[0] = p.coulomb[1] = 0.0;
  return p;
}

/// A consistent moving state at C with end-effector velocity v.
FiveBarState moving(const FiveBarPlant& plant, const Point& c, const Point& v) {
  FiveBarState s;
  EXPECT_TRUE(plant.kinematics().inverse(c, s.q));
  s.x = c;
  s.x_dot = v;
  s.q_dot = plant.kinematics().jacobians(c, s.q).j_inv * v;
  return s;
}

TEST(FiveBarPlant, FrictionlessFreeMotionConservesEnergyAndKeepsTheLoopClosed) {
  const FiveBarPlantParameters p = frictionless();
  FiveBarPlant plant(dextar(), p, 1e-3);
  plant.setState(moving(plant, Point(0.03, 0.13), Point(0.2, -0.1)));
  const double energy = plant.kineticEnergy();
  ASSERT_GT(energy, 1e-3);
  for (int n = 0; n < 100; ++n) {
    ASSERT_TRUE(plant.step(Joints::Zero()));
    EXPECT_LT(plant.constraintError(), 1e-12);
  }
  EXPECT_NEAR(plant.kineticEnergy(), energy, 1e-4 * energy);
}

TEST(FiveBarPlant, CoulombFrictionBringsItToRest) {
  FiveBarPlant plant(dextar(), FiveBarPlantParameters{}, 1e-3);
  plant.setState(moving(plant, Point(0.0, 0.13), Point(0.1, 0.0)));
  for (int n = 0; n < 500; ++n) ASSERT_TRUE(plant.step(Joints::Zero()));
  EXPECT_LT(plant.state().q_dot.norm(), 0.05);
}

TEST(FiveBarPlant, TorqueSaturatesAtTheLimit) {
  const FiveBarPlantParameters p = frictionless();
  FiveBarPlant limited(dextar(), p, 1e-3), at_limit(dextar(), p, 1e-3);
  ASSERT_TRUE(limited.reset(Point(0.0, 0.13)));
  ASSERT_TRUE(at_limit.reset(Point(0.0, 0.13)));
  limited.step(Joints(50.0, -50.0));
  at_limit.step(Joints(8.0, -8.0));
  EXPECT_LT((limited.state().q - at_limit.state().q).norm(), 1e-15);
}

TEST(FiveBarPlant, PassesThroughTheType2SingularityWellPosed) {
  // From (0, 0.15) down the symmetry axis at 0.5 m/s, no torque, no friction: the reduced
  // model would divide by det A = 0 at y = 0.0845; the constrained one carries on, and the
  // robot comes out in the other assembly mode.
  const FiveBarPlantParameters p = frictionless();
  FiveBarPlant plant(dextar(), p, 1e-3);
  plant.setState(moving(plant, Point(0.0, 0.15), Point(0.0, -0.5)));
  const double energy = plant.kineticEnergy();
  const double delta0 = plant.kinematics().delta(plant.state().x, plant.state().q);
  double min_abs_delta = 1.0;
  for (int n = 0; n < 250 && plant.state().x.y() > 0.04; ++n) {
    ASSERT_TRUE(plant.step(Joints::Zero())) << "cycle " << n;
    min_abs_delta = std::min(min_abs_delta,
                             std::abs(plant.kinematics().delta(plant.state().x, plant.state().q)));
    ASSERT_LT(plant.constraintError(), 1e-10);
  }
  EXPECT_LT(plant.state().x.y(), 0.06) << "it went through";
  EXPECT_LT(min_abs_delta, 0.05) << "close to the singularity on the way";
  EXPECT_LT(delta0 * plant.kinematics().delta(plant.state().x, plant.state().q), 0.0)
      << "assembly mode changed";
  EXPECT_NEAR(plant.kineticEnergy(), energy, 1e-3 * energy);
}

}  // namespace
}  // namespace nacelle::plant
