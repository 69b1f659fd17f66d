// SPDX-License-Identifier: GPL-3.0-or-later
#include "plant/five_bar_plant.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "robots/friction.hpp"

namespace nacelle::plant {
namespace {

using five_bar::Joints;
using five_bar::Point;

}  // namespace

FiveBarPlant::FiveBarPlant(const five_bar::FiveBarModel& model,
                           const FiveBarPlantParameters& parameters, double period)
    : kinematics_(model), parameters_(parameters), period_(period), substeps_(parameters.substeps) {
  const double k = parameters_.loop_stiffness;
  if (k > 0.0) {
    const double l = model.link_length, m = parameters_.platform_mass;
    const double inertia = std::min(parameters_.motor_inertia[0], parameters_.motor_inertia[1]);
    const double omega = std::sqrt(k * (2.0 / m + l * l / inertia));
    substeps_ = std::max(substeps_, static_cast<int>(std::ceil(period * omega / 0.3)));
    // ζ of the platform between its two chains: c = 2ζ√(k m / 2) per chain (two in parallel).
    loop_damping_ = 2.0 * parameters_.loop_damping_ratio * std::sqrt(0.5 * k * m);
  }
}

bool FiveBarPlant::reset(const Point& c) {
  Joints q;
  if (!kinematics_.inverse(c, q)) return false;
  state_ = FiveBarState{q, Joints::Zero(), c, Point::Zero()};
  keepElbows();
  return true;
}

FiveBarPlant::Rates FiveBarPlant::accelerations(const FiveBarState& s, const Joints& torque) const {
  // The elbows once for the Jacobians and the velocity product.
  const five_bar::Elbows e = kinematics_.elbows(s.q);
  const five_bar::Jacobians j = kinematics_.jacobians(s.x, s.q, e);
  const Eigen::Vector2d bias = kinematics_.velocityProduct(s.x, e, s.x_dot, s.q_dot);
  // The KKT system by its Schur complement: with M_q and M_x diagonal, q̈ = M_q⁻¹(f + Bᵀλ) and
  // ẍ = M_x⁻¹Aᵀλ, and the constraint B q̈ + A ẍ = −bias leaves a 2×2 system for λ,
  // S λ = −bias − B M_q⁻¹ f with S = B M_q⁻¹ Bᵀ + A M_x⁻¹ Aᵀ, positive definite whenever [B A]
  // has full rank (away from Type 1, including at a Type 2 singularity). Same solution as
  // the 6×6 LU, a fifth of the cost.
  Eigen::Vector2d force;
  for (int i = 0; i < 2; ++i) {
    const double limit = parameters_.torque_limit;
    force[i] =
        std::clamp(torque[i], -limit, limit) - parameters_.viscous[i] * s.q_dot[i] -
        parameters_.coulomb[i] * friction::smoothSign(s.q_dot[i], parameters_.coulomb_smoothing);
  }
  const Eigen::Vector2d inertia_inverse(1.0 / parameters_.motor_inertia[0],
                                        1.0 / parameters_.motor_inertia[1]);
  const double mass_inverse = 1.0 / parameters_.platform_mass;
  const Eigen::Matrix2d b_scaled = j.b * inertia_inverse.asDiagonal();
  const Eigen::Matrix2d schur = b_scaled * j.b.transpose() + mass_inverse * (j.a * j.a.transpose());
  const Eigen::Vector2d lambda = schur.inverse() * (-bias - b_scaled * force);
  return {inertia_inverse.cwiseProduct(force + j.b.transpose() * lambda),
          mass_inverse * (j.a.transpose() * lambda)};
}

Eigen::Vector2d FiveBarPlant::tensions(const FiveBarState& s) const {
  if (!(parameters_.loop_stiffness > 0.0)) return Eigen::Vector2d::Zero();
  return tensions(s, kinematics_.elbows(s.q));
}

Eigen::Vector2d FiveBarPlant::tensions(const FiveBarState& s, const five_bar::Elbows& e) const {
  if (!(parameters_.loop_stiffness > 0.0)) return Eigen::Vector2d::Zero();
  const Point elbow[2] = {e.b, e.d};
  const Point motor[2] = {kinematics_.motorA(), kinematics_.motorE()};
  Eigen::Vector2d t;
  for (int i = 0; i < 2; ++i) {
    const Point chain = s.x - elbow[i];
    const Point radial = elbow[i] - motor[i];
    t[i] = tension(chain, chain.norm(), Point(-radial.y(), radial.x()), s.q_dot[i], s.x_dot);
  }
  return t;
}

FiveBarPlant::Rates FiveBarPlant::compliantAccelerations(const FiveBarState& s,
                                                         const five_bar::Elbows& e,
                                                         const Joints& torque) const {
  // One pass per chain: the elbows' trigonometry and each chain's length are paid once for
  // the tension and the direction both (an evaluation is a chain of dependent latencies, 40
  // of them a control cycle).
  const Point elbow[2] = {e.b, e.d};
  const Point motor[2] = {kinematics_.motorA(), kinematics_.motorE()};
  Rates r;
  Point platform_force = Point::Zero();
  for (int i = 0; i < 2; ++i) {
    const Point chain = s.x - elbow[i];
    const double squared = chain.squaredNorm();
    const double length = std::sqrt(squared);
    const Point u = squared > 0.0 ? Point(chain / length) : chain;  // chain.normalized()
    const Point radial = elbow[i] - motor[i];
    const Point d_elbow(-radial.y(), radial.x());  // ∂B_i/∂q_i
    const double t = tension(chain, length, d_elbow, s.q_dot[i], s.x_dot);
    const double limit = parameters_.torque_limit;
    const double drive =
        std::clamp(torque[i], -limit, limit) - parameters_.viscous[i] * s.q_dot[i] -
        parameters_.coulomb[i] * friction::smoothSign(s.q_dot[i], parameters_.coulomb_smoothing);
    r.q_ddot[i] = (drive + t * u.dot(d_elbow)) / parameters_.motor_inertia[i];
    platform_force -= t * u;
  }
  r.x_ddot = platform_force / parameters_.platform_mass;
  return r;
}

bool FiveBarPlant::project(FiveBarState& s) const {
  const double l = kinematics_.model().link_length;
  // Positions: Newton steps on h(x, q) = 0 along the least-norm direction of [B A].
  for (int iteration = 0; iteration < 5; ++iteration) {
    const five_bar::Elbows e = kinematics_.elbows(s.q);
    const Eigen::Vector2d h((s.x - e.b).squaredNorm() - l * l, (s.x - e.d).squaredNorm() - l * l);
    if (h.cwiseAbs().maxCoeff() < 1e-14) break;
    const five_bar::Jacobians j = kinematics_.jacobians(s.x, s.q, e);
    Eigen::Matrix<double, 2, 4> g;
    g << j.b, j.a;
    const Eigen::Matrix<double, 4, 1> step = -g.transpose() * (g * g.transpose()).inverse() * h;
    s.q += step.head<2>();
    s.x += step.tail<2>();
  }
  // Velocities: remove the part that would open the loop.
  const five_bar::Jacobians j = kinematics_.jacobians(s.x, s.q);
  Eigen::Matrix<double, 2, 4> g;
  g << j.b, j.a;
  Eigen::Matrix<double, 4, 1> v;
  v << s.q_dot, s.x_dot;
  v -= g.transpose() * (g * g.transpose()).inverse() * (g * v);
  s.q_dot = v.head<2>();
  s.x_dot = v.tail<2>();
  return s.q.allFinite() && s.x.allFinite() && v.allFinite();
}

bool FiveBarPlant::step(const Joints& torque) {
  const double h = period_ / substeps_;
  const bool springs = compliant();
  FiveBarState s = state_;
  std::array<units::CosSin, 2> trig = trig_;  // of s.q
  for (int n = 0; n < substeps_; ++n) {
    // A stage's motor angles are a small step from s's, whose trigonometry is known: the
    // series of units/nearby_angle.hpp in place of two libm sincos (four fifths of them).
    const auto stageElbows = [&](const FiveBarState& stage) {
      return kinematics_.elbows(
          units::cosSinAfterStep(s.q[0], trig[0].cos, trig[0].sin, stage.q[0] - s.q[0]),
          units::cosSinAfterStep(s.q[1], trig[1].cos, trig[1].sin, stage.q[1] - s.q[1]));
    };
    const auto rates = [&](const FiveBarState& stage) {
      return springs ? compliantAccelerations(stage, stageElbows(stage), torque)
                     : this->accelerations(stage, torque);
    };
    const auto at = [&](const FiveBarState& base, const Rates& r, double dt,
                        const FiveBarState& rate_of) {
      FiveBarState next = base;
      next.q += dt * rate_of.q_dot;
      next.x += dt * rate_of.x_dot;
      next.q_dot += dt * r.q_ddot;
      next.x_dot += dt * r.x_ddot;
      return next;
    };
    // The first stage of the period starts at the state the last step ended in, whose elbows
    // that step kept (and a record may have read).
    const Rates k1 = springs && n == 0 ? compliantAccelerations(s, elbows_, torque) : rates(s);
    const FiveBarState s2 = at(s, k1, h / 2, s);
    const Rates k2 = rates(s2);
    const FiveBarState s3 = at(s, k2, h / 2, s2);
    const Rates k3 = rates(s3);
    const FiveBarState s4 = at(s, k3, h, s3);
    const Rates k4 = rates(s4);
    FiveBarState next = s;
    next.q += h / 6 * (s.q_dot + 2 * s2.q_dot + 2 * s3.q_dot + s4.q_dot);
    next.x += h / 6 * (s.x_dot + 2 * s2.x_dot + 2 * s3.x_dot + s4.x_dot);
    next.q_dot += h / 6 * (k1.q_ddot + 2 * k2.q_ddot + 2 * k3.q_ddot + k4.q_ddot);
    next.x_dot += h / 6 * (k1.x_ddot + 2 * k2.x_ddot + 2 * k3.x_ddot + k4.x_ddot);
    // All four finite in one test: v − v is 0 for a finite v and NaN otherwise.
    if (springs ? !(((next.q - next.q) + (next.x - next.x) + (next.q_dot - next.q_dot) +
                     (next.x_dot - next.x_dot))
                        .array() == 0.0)
                       .all()
                : !project(next))
      return false;
    s = next;
    // The next sub-step's from libm: the series' rounding must not add up over a crossing.
    // (The rigid loop's stages compute their own elbows.)
    if (springs && n + 1 < substeps_) {
      trig = {units::CosSin{std::cos(s.q[0]), std::sin(s.q[0])},
              units::CosSin{std::cos(s.q[1]), std::sin(s.q[1])}};
    }
  }
  state_ = s;
  keepElbows();
  return true;
}

five_bar::Joints FiveBarPlant::measuredAngles() const {
  const double r = parameters_.encoder_resolution;
  if (r <= 0.0) return state_.q;
  return Joints(r * std::round(state_.q[0] / r), r * std::round(state_.q[1] / r));
}

double FiveBarPlant::kineticEnergy() const {
  return 0.5 * (parameters_.motor_inertia[0] * state_.q_dot[0] * state_.q_dot[0] +
                parameters_.motor_inertia[1] * state_.q_dot[1] * state_.q_dot[1] +
                parameters_.platform_mass * state_.x_dot.squaredNorm());
}

double FiveBarPlant::elasticEnergy() const {
  const double k = parameters_.loop_stiffness, l = kinematics_.model().link_length;
  if (!(k > 0.0)) return 0.0;
  const Eigen::Vector2d stretch = chainLengths() - Eigen::Vector2d::Constant(l);
  return 0.5 * k * stretch.squaredNorm();
}

Eigen::Vector2d FiveBarPlant::chainLengths() const {
  const five_bar::Elbows e = kinematics_.elbows(state_.q);
  return {(state_.x - e.b).norm(), (state_.x - e.d).norm()};
}

Eigen::Vector2d FiveBarPlant::chainTensions() const {
  return tensions(state_);
}

Eigen::Vector2d FiveBarPlant::chainTensions(const five_bar::Elbows& elbows) const {
  return tensions(state_, elbows);
}

double FiveBarPlant::constraintError() const {
  const double l = kinematics_.model().link_length;
  const five_bar::Elbows e = kinematics_.elbows(state_.q);
  return std::max(std::abs((state_.x - e.b).squaredNorm() - l * l),
                  std::abs((state_.x - e.d).squaredNorm() - l * l));
}

}  // namespace nacelle::plant
