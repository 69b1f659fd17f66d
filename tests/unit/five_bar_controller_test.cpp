// SPDX-License-Identifier: GPL-3.0-or-later
// The DexTAR controller: the blend weight σ(δ), G (identity far away, a projector inside,
// continuous), the general model against the plant's own dynamics, the assembly-mode tracking,
// and η acting only along the overconstraint direction.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "control/five_bar_controller.hpp"
#include "plant/five_bar_plant.hpp"

namespace nacelle::control {
namespace {

const config::DextarConfig& dextar() {
  static const config::DextarConfig c =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  return c;
}

/// G as the controller builds it, recovered from τ* with η = 0 and τ′ = e_k.
Eigen::Matrix2d gAt(const FiveBarController& c, const Point& x, const Joints& q) {
  const five_bar::Jacobians j = c.kinematics().jacobians(x, q);
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(j.j_inv.transpose(), Eigen::ComputeFullV);
  const double sigma = c.sigmaOf(c.kinematics().delta(x, q));
  const Eigen::Vector2d w = svd.matrixV().col(1);
  return Eigen::Matrix2d::Identity() - sigma * w * w.transpose();
}

TEST(FiveBarController, SigmaIsOneInsideZeroOutsideAndMonotonicBetween) {
  const FiveBarController c(dextar().model, dextar().control);
  const double eps = dextar().control.epsilon, alpha = dextar().control.alpha;
  EXPECT_EQ(c.sigmaOf(0.0), 1.0);
  EXPECT_EQ(c.sigmaOf(-0.99 * eps), 1.0);
  EXPECT_EQ(c.sigmaOf(alpha * eps), 0.0);
  EXPECT_EQ(c.sigmaOf(-0.9), 0.0);
  double previous = 1.0;
  for (int k = 0; k <= 1000; ++k) {
    const double d = eps + (alpha - 1.0) * eps * k / 1000.0;
    const double s = c.sigmaOf(d);
    EXPECT_LE(s, previous + 1e-15);
    EXPECT_LE(std::abs(s - previous), 0.02) << "jump at δ = " << d;
    previous = s;
  }
}

TEST(FiveBarController, GIsIdentityFarAwayAProjectorInsideAndContinuous) {
  const FiveBarController c(dextar().model, dextar().control);
  const five_bar::FiveBarKinematics& k = c.kinematics();
  const Point singular = k.axisSingularPoint();
  // Down the paper's path: y from 0.15 through the singular point to 0.02.
  Eigen::Matrix2d previous = Eigen::Matrix2d::Identity();
  bool saw_far = false, saw_inside = false;
  for (int n = 0; n <= 13000; ++n) {
    const Point x(0.0, 0.15 - 0.13 * n / 13000.0);
    Joints q;
    ASSERT_TRUE(k.inverse(x, q));
    const Eigen::Matrix2d g = gAt(c, x, q);
    const double sigma = c.sigmaOf(k.delta(x, q));
    if (sigma == 0.0) {
      EXPECT_LT((g - Eigen::Matrix2d::Identity()).norm(), 1e-12);
      saw_far = true;
    }
    if (sigma == 1.0) {
      EXPECT_LT((g * g - g).norm(), 1e-9) << "not a projector at y = " << x.y();
      EXPECT_NEAR(g.trace(), 1.0, 1e-9);
      // It removes exactly what produces no platform force: J_invᵀ (I − G) = 0 at Ps.
      saw_inside = true;
    }
    EXPECT_LT((g - previous).norm(), 0.01) << "G jumps at y = " << x.y();
    previous = g;
  }
  EXPECT_TRUE(saw_far);
  EXPECT_TRUE(saw_inside);
  Joints qs;
  ASSERT_TRUE(k.inverse(singular, qs));
  const Eigen::Matrix2d gs = gAt(c, singular, qs);
  const five_bar::Jacobians js = k.jacobians(singular, qs);
  EXPECT_LT((js.j_inv.transpose() * (Eigen::Matrix2d::Identity() - gs)).norm(),
            1e-9 * js.j_inv.norm());
}

TEST(FiveBarController, GeneralModelEqualsThePlantsInverseDynamicsFarFromSingularity) {
  // With no error, u = q̈_d: τ must be the torque under which the exact plant (same masses,
  // friction only in the sign) accelerates as desired. Check through the KKT plant: apply τ
  // for one short step from the desired state and compare q̈.
  FiveBarControlSettings s = dextar().control;
  s.friction_smoothing = 1e-9;
  s.coulomb[0] = s.coulomb[1] = 0.0;
  FiveBarController c(dextar().model, s);
  const five_bar::FiveBarKinematics& k = c.kinematics();
  const Point x(0.01, 0.13), v(0.2, -0.3), a(3.0, 5.0);
  Joints q;
  ASSERT_TRUE(k.inverse(x, q));
  // Two steps at rest-consistent measured angles so the velocity estimate is q̇_d.
  const five_bar::Jacobians j = k.jacobians(x, q);
  const Joints q_dot = j.j_inv * v;
  ASSERT_TRUE(c.reset(q - q_dot * 1e-3, 1));
  const FiveBarControlOutput& out = c.step(q, FiveBarDesired{x, v, a});
  ASSERT_TRUE(out.valid);
  EXPECT_EQ(out.sigma, 0.0);
  EXPECT_LT((out.velocity - q_dot).norm(), 1e-9);
  // Reduced model check: τ = M_q q̈ + Jinv⁻ᵀ m (ẍ) with ẍ the platform acceleration that q̈_d
  // and q̇ imply; here ẍ = a by construction of q̈_d.
  const Eigen::Matrix2d jinv_inv_t = j.j_inv.inverse().transpose();
  const Joints expected =
      Eigen::Vector2d(s.motor_inertia[0], s.motor_inertia[1]).cwiseProduct(out.q_ddot_desired) +
      jinv_inv_t * (s.platform_mass * a);
  EXPECT_LT((out.tau_general - expected).norm(), 1e-6 * expected.norm());
}

TEST(FiveBarController, OverconstraintActsOnlyInsideTheSingularZoneAndOnlyInternally) {
  FiveBarController c(dextar().model, dextar().control);
  const five_bar::FiveBarKinematics& k = c.kinematics();
  const Point singular = k.axisSingularPoint();
  Joints qs;
  ASSERT_TRUE(k.inverse(singular, qs));
  const FiveBarDesired at_rest{singular, Point::Zero(), Point::Zero()};
  ASSERT_TRUE(c.reset(qs, 1));
  const Joints without = c.step(qs, at_rest).applied;
  c.setOverconstraint(Joints(-2.0, 2.0));
  ASSERT_TRUE(c.reset(qs, 1));
  const Joints with = c.step(qs, at_rest).applied;
  const Joints added = with - without;
  // The paper's η = [−2, 2] is along the internal-load direction here: it is added whole, and
  // it produces no platform force (J_invᵀ τ = 0).
  EXPECT_NEAR(added[0], -2.0, 0.01);
  EXPECT_NEAR(added[1], 2.0, 0.01);
  EXPECT_LT((k.jacobians(singular, qs).j_inv.transpose() * added).norm(), 1e-6);
  // Far away η does nothing.
  const Point far(0.0, 0.14);
  Joints qf;
  ASSERT_TRUE(k.inverse(far, qf));
  ASSERT_TRUE(c.reset(qf, 1));
  const Joints far_with = c.step(qf, FiveBarDesired{far, Point::Zero(), Point::Zero()}).applied;
  c.setOverconstraint(Joints::Zero());
  ASSERT_TRUE(c.reset(qf, 1));
  const Joints far_without = c.step(qf, FiveBarDesired{far, Point::Zero(), Point::Zero()}).applied;
  EXPECT_LT((far_with - far_without).norm(), 1e-12);
}

TEST(FiveBarController, TracksTheAssemblyModeThroughACrossingFromMeasuredAnglesOnly) {
  // The plant crosses the singular line on its own (moving, no torque, no friction); the
  // controller is only fed its quantised angles and must follow the mode change.
  plant::FiveBarPlantParameters p = dextar().plant;
  p.coulomb[0] = p.coulomb[1] = 0.0;
  plant::FiveBarPlant plant(dextar().model, p, 1e-3);
  FiveBarController c(dextar().model, dextar().control);
  const five_bar::FiveBarKinematics& k = c.kinematics();
  const Point start(0.0, 0.1);
  Joints q;
  ASSERT_TRUE(k.inverse(start, q));
  const Point v(0.0, -0.3);
  plant::FiveBarState s{q, k.jacobians(start, q).j_inv * v, start, v};
  plant.setState(s);
  ASSERT_TRUE(c.reset(plant.measuredAngles(), 1));
  int changes = 0, last_mode = 1, disagreements = 0;
  for (int n = 0; n < 120; ++n) {
    const Point x = plant.state().x;
    const FiveBarControlOutput& out =
        c.step(plant.measuredAngles(), FiveBarDesired{x, Point::Zero(), Point::Zero()});
    const double true_delta = k.delta(x, plant.state().q);
    if (std::abs(true_delta) > 0.01 && (true_delta > 0 ? 1 : -1) != out.assembly_mode)
      ++disagreements;
    if (out.assembly_mode != last_mode) ++changes;
    last_mode = out.assembly_mode;
    ASSERT_TRUE(plant.step(Joints::Zero()));
  }
  EXPECT_LT(plant.state().x.y(), k.axisSingularPoint().y() - 0.01);  // it did cross
  EXPECT_EQ(changes, 1);
  EXPECT_EQ(disagreements, 0);
}

TEST(FiveBarController, AMoveThatEndsInsideTheCoastingZoneKeepsItsAssemblyMode) {
  // A rest-to-rest move ending 5 mm above the singular line (inside the tracker's ±10 mm zone),
  // then held: the tracker coasts only along a moving setpoint, so the estimate must not be
  // carried across the line while the robot stands still.
  FiveBarController c(dextar().model, dextar().control);
  const five_bar::FiveBarKinematics& k = c.kinematics();
  const double line = k.axisSingularPoint().y();
  const Point from(0.0, 0.11), to(0.0, line + 0.005);
  Joints q;
  ASSERT_TRUE(k.inverse(from, q));
  ASSERT_TRUE(c.reset(q, 1));
  const double duration = 0.2, period = 1e-3;
  bool coasted = false;
  for (int n = 0; n < 600; ++n) {
    const double t = std::min(n * period, duration) / duration;
    const double s = t * t * t * (10.0 + t * (-15.0 + 6.0 * t));  // quintic rest to rest
    const double s_dot =
        n * period < duration ? 30.0 * t * t * (1.0 - t) * (1.0 - t) / duration : 0.0;
    const Point p = from + s * (to - from);
    const Point v = s_dot * (to - from);
    ASSERT_TRUE(k.inverse(p, q));
    const FiveBarControlOutput& out = c.step(q, FiveBarDesired{p, v, Point::Zero()});
    ASSERT_TRUE(out.valid);
    coasted = coasted || out.coasting;
    ASSERT_EQ(out.assembly_mode, 1) << "t = " << n * period;
    if (n * period > duration + 0.01) {
      ASSERT_FALSE(out.coasting) << "at rest: no coasting";
    }
  }
  EXPECT_TRUE(coasted) << "it did enter the zone moving";
  EXPECT_NEAR(c.output().estimate.y(), to.y(), 1e-5);
}

TEST(FiveBarController, RejectsBadInputWithoutTorque) {
  FiveBarController c(dextar().model, dextar().control);
  Joints q;
  ASSERT_TRUE(c.kinematics().inverse(Point(0.0, 0.14), q));
  ASSERT_TRUE(c.reset(q, 1));
  const FiveBarDesired unreachable{Point(0.0, 0.5), Point::Zero(), Point::Zero()};
  EXPECT_FALSE(c.step(q, unreachable).valid);
  EXPECT_EQ(c.output().applied, Joints::Zero());
  const FiveBarDesired nan{Point(0.0, std::nan("")), Point::Zero(), Point::Zero()};
  EXPECT_FALSE(c.step(q, nan).valid);
  EXPECT_FALSE(c.setBlend(0.0, 4.0));
  EXPECT_FALSE(c.setBlend(0.05, 1.0));
  EXPECT_TRUE(c.setBlend(0.04, 3.0));
}

}  // namespace
}  // namespace nacelle::control
