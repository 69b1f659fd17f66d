// SPDX-License-Identifier: GPL-3.0-or-later
// DexTAR's loop compliance (issue 14): each distal chain a spring of the stiffness budget's
// k_eff. Off, the plant is the rigid one exactly; on, a static load N shortens a chain by N/k,
// energy (kinetic + elastic) is conserved without friction, damping and control, and the
// stiffness budget in dextar.yaml is what the loader sums.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "plant/five_bar_plant.hpp"

namespace nacelle::plant {
namespace {

using five_bar::Joints;
using five_bar::Point;

const config::DextarConfig& dextar() {
  static const config::DextarConfig c =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  return c;
}

FiveBarPlantParameters compliant(double k, double damping, bool friction) {
  FiveBarPlantParameters p = dextar().plant;
  p.loop_stiffness = k;
  p.loop_damping_ratio = damping;
  if (!friction) p.coulomb[0] = p.coulomb[1] = 0.0;
  return p;
}

TEST(FiveBarCompliance, TheBudgetIsTheSeriesSumOfItsTerms) {
  // The terms as dextar.yaml gives them (N/m along a chain).
  const double terms[] = {5.75e7, 2.0e7, 2.0e7, 1.71e6, 2.8e6, 5.0e7};
  double compliance = 0.0;
  for (double k : terms) compliance += 1.0 / k;
  EXPECT_NEAR(dextar().loop_stiffness, 1.0 / compliance, 1.0);
  EXPECT_NEAR(dextar().loop_stiffness, 9.27e5, 0.01e5);
  EXPECT_TRUE(dextar().compliant_loop);
  EXPECT_EQ(dextar().plant.loop_stiffness, dextar().loop_stiffness);
  EXPECT_DOUBLE_EQ(dextar().plant.loop_damping_ratio, 0.02);
}

TEST(FiveBarCompliance, ABadBudgetTermIsRefusedByName) {
  std::ifstream in(config::defaultRobotConfig("dextar"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string good = "elbow_joint:           {value: 2.0e7";
  const std::size_t at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, good.size(), "elbow_joint:           {value: -3");
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "bad-budget.yaml";
  std::ofstream(file) << text;
  try {
    config::loadDextarConfig(file);
    FAIL() << "a negative stiffness was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loop_stiffness.elbow_joint"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(file);
}

TEST(FiveBarCompliance, OffItIsTheRigidPlantExactly) {
  FiveBarPlantParameters rigid = dextar().plant;
  rigid.loop_stiffness = 0.0;
  FiveBarPlantParameters reference;  // the struct's defaults: rigid
  reference.motor_inertia[0] = rigid.motor_inertia[0];
  reference.motor_inertia[1] = rigid.motor_inertia[1];
  reference.coulomb[0] = rigid.coulomb[0];
  reference.coulomb[1] = rigid.coulomb[1];
  reference.platform_mass = rigid.platform_mass;
  reference.coulomb_smoothing = rigid.coulomb_smoothing;
  reference.encoder_resolution = rigid.encoder_resolution;
  reference.loop_damping_ratio = 0.3;  // ignored without a stiffness
  FiveBarPlant a(dextar().model, rigid, 1e-3), b(dextar().model, reference, 1e-3);
  ASSERT_TRUE(a.reset(Point(0.02, 0.14)));
  ASSERT_TRUE(b.reset(Point(0.02, 0.14)));
  EXPECT_FALSE(a.compliant());
  EXPECT_EQ(a.substeps(), dextar().plant.substeps);
  for (int n = 0; n < 300; ++n) {
    const Joints torque(2.0 * std::sin(0.02 * n), -1.5 * std::cos(0.03 * n));
    ASSERT_TRUE(a.step(torque));
    ASSERT_TRUE(b.step(torque));
  }
  EXPECT_EQ(a.state().q, b.state().q);
  EXPECT_EQ(a.state().x, b.state().x);
  EXPECT_EQ(a.elasticEnergy(), 0.0);
  EXPECT_LT(a.constraintError(), 1e-12);
}

TEST(FiveBarCompliance, AStaticLoadChangesEachChainByNOverK) {
  // At the Type 2 singular point the two chains are collinear, so opposed motor torques load
  // them and move nothing else: an internal load, the overconstraint the paper is about.
  // Pulling (η = [2, −2], stable) held until the damped springs settle; then the statics of
  // each motor, τ_i + T_i (u_i · ∂B_i/∂q_i) = 0, give the tension T_i from the torque alone,
  // and |C − B_i| must be l + T_i/k.
  const double k = dextar().loop_stiffness, l = dextar().model.link_length;
  FiveBarPlant plant(dextar().model, compliant(k, 0.5, false), 1e-3);
  ASSERT_TRUE(plant.reset(plant.kinematics().axisSingularPoint()));
  const Joints torque(2.0, -2.0);
  // 0.2 s: the chains settle in ~50 ms. (Without position control the five-bar's own two
  // degrees of freedom are free; an internal torque does no work along them at this point, so
  // the pose drifts only slowly and the statics hold.)
  for (int n = 0; n < 200; ++n) ASSERT_TRUE(plant.step(torque));
  ASSERT_LT(plant.state().q_dot.norm(), 1e-3);
  ASSERT_LT(plant.state().x_dot.norm(), 1e-4);
  const five_bar::Elbows e = plant.kinematics().elbows(plant.state().q);
  const Point elbow[2] = {e.b, e.d};
  const Point motor[2] = {plant.kinematics().motorA(), plant.kinematics().motorE()};
  for (int i = 0; i < 2; ++i) {
    const Point u = (plant.state().x - elbow[i]).normalized();
    const Point radial = elbow[i] - motor[i];
    const double arm = u.dot(Point(-radial.y(), radial.x()));
    const double tension = -torque[i] / arm;
    EXPECT_GT(tension, 20.0) << "chain " << i;  // η/y ≈ 24 N
    EXPECT_NEAR(plant.chainLengths()[i], l + tension / k, 1e-3 * tension / k) << "chain " << i;
    EXPECT_NEAR(plant.chainTensions()[i], tension, 1e-3 * tension);
  }
}

TEST(FiveBarCompliance, ACompressionAtTheSingularPointBucklesThePlatformOffTheLine) {
  // The paper's η = [−2, 2] squeezes the collinear chains: across them the platform then has a
  // negative stiffness −ΣN/l, and the smallest disturbance grows — it leaves the line.
  // Pulled instead, it stays there.
  const auto offset_after = [](const Joints& torque, Eigen::Vector2d& tension) {
    FiveBarPlant plant(dextar().model, compliant(dextar().loop_stiffness, 0.02, false), 1e-3);
    const Point singular = plant.kinematics().axisSingularPoint();
    EXPECT_TRUE(plant.reset(singular));
    FiveBarState s = plant.state();
    s.x += Point(0.0, 1e-6);  // a micrometre off the line
    plant.setState(s);
    for (int n = 0; n < 100; ++n) EXPECT_TRUE(plant.step(torque));
    tension = plant.chainTensions();
    return std::abs(plant.state().x.y() - singular.y());
  };
  Eigen::Vector2d squeezed, pulled;
  EXPECT_GT(offset_after(Joints(-2.0, 2.0), squeezed), 1e-4);
  EXPECT_LT(offset_after(Joints(2.0, -2.0), pulled), 5e-5);
  EXPECT_LT(squeezed.maxCoeff(), 0.0);  // still compressed when it left
  EXPECT_GT(pulled.minCoeff(), 20.0);
}

TEST(FiveBarCompliance, EnergyIsConservedWithoutFrictionDampingOrControl) {
  for (double scale : {0.3, 1.0, 3.0}) {
    FiveBarPlant plant(dextar().model, compliant(scale * dextar().loop_stiffness, 0.0, false),
                       1e-3);
    FiveBarState s;
    ASSERT_TRUE(plant.kinematics().inverse(Point(0.03, 0.13), s.q));
    s.x = Point(0.03, 0.13) + Point(2e-5, -1e-5);  // chains stretched a little: they ring
    s.q_dot = Joints(1.5, -2.0);
    s.x_dot = Point(0.1, 0.2);
    plant.setState(s);
    const double energy = plant.kineticEnergy() + plant.elasticEnergy();
    ASSERT_GT(plant.elasticEnergy(), 1e-5);
    for (int n = 0; n < 200; ++n) ASSERT_TRUE(plant.step(Joints::Zero()));
    // RK4 at h·ω ≤ 0.3 damps the chain mode by ~1e-5 of its energy per sub-step: 1e-3 over
    // 0.2 s, far below the 2 % structural damping the configuration adds, and far below what a
    // wrong sign in a force or torque would do.
    EXPECT_NEAR(plant.kineticEnergy() + plant.elasticEnergy(), energy, 1e-3 * energy)
        << "k x " << scale << " with " << plant.substeps() << " sub-steps";
  }
}

TEST(FiveBarCompliance, TheSubStepsFollowTheStiffness) {
  // h·ω ≤ 0.3 for the fastest mode √(k (2/m + l²/I)).
  for (double scale : {0.1, 1.0, 10.0}) {
    const FiveBarPlantParameters p = compliant(scale * dextar().loop_stiffness, 0.02, true);
    FiveBarPlant plant(dextar().model, p, 1e-3);
    const double l = dextar().model.link_length;
    const double omega =
        std::sqrt(p.loop_stiffness * (2.0 / p.platform_mass + l * l / p.motor_inertia[0]));
    EXPECT_LE(1e-3 / plant.substeps() * omega, 0.3 + 1e-9) << scale;
    EXPECT_GE(plant.substeps(), p.substeps);
  }
}

TEST(FiveBarCompliance, ItGoesThroughTheSingularityWithoutFailing) {
  // A free pass across the singular line at the crossing's speed: the springs have no
  // singularity, the plant stays healthy and comes out in the other assembly mode.
  FiveBarPlant plant(dextar().model, compliant(dextar().loop_stiffness, 0.02, false), 1e-3);
  const Point start(0.0, 0.095);
  FiveBarState s;
  ASSERT_TRUE(plant.kinematics().inverse(start, s.q));
  s.x = start;
  s.x_dot = Point(0.0, -0.4);
  s.q_dot = plant.kinematics().jacobians(start, s.q).j_inv * s.x_dot;
  plant.setState(s);
  const double before = plant.kinematics().delta(plant.state().x, plant.state().q);
  for (int n = 0; n < 60; ++n) ASSERT_TRUE(plant.step(Joints::Zero()));
  const double after = plant.kinematics().delta(plant.state().x, plant.state().q);
  EXPECT_GT(before, 0.05);
  EXPECT_LT(after, -0.05);
}

}  // namespace
}  // namespace nacelle::plant
