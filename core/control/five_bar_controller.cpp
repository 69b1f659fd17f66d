// SPDX-License-Identifier: GPL-3.0-or-later
#include "control/five_bar_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/LU>

#include <Eigen/SVD>
#include "robots/friction.hpp"

namespace nacelle::control {
FiveBarController::FiveBarController(const five_bar::FiveBarModel& model,
                                     const FiveBarControlSettings& settings)
    : kinematics_(model), settings_(settings), period_(1.0 / settings.rate) {
  setGains(settings.natural_frequency, settings.damping_ratio);
}

void FiveBarController::setGains(double natural_frequency, double damping_ratio) {
  const double omega = 2.0 * std::numbers::pi * natural_frequency;
  kp_ = omega * omega;
  kv_ = 2.0 * damping_ratio * omega;
  settings_.natural_frequency = natural_frequency;
  settings_.damping_ratio = damping_ratio;
}

bool FiveBarController::setBlend(double epsilon, double alpha) {
  if (!(epsilon > 0.0 && epsilon < 1.0 && alpha > 1.0 && std::isfinite(alpha))) return false;
  settings_.epsilon = epsilon;
  settings_.alpha = alpha;
  return true;
}

double FiveBarController::sigmaOf(double delta) const {
  const double d = std::abs(delta);
  const double low = settings_.epsilon, high = settings_.alpha * settings_.epsilon;
  if (d < low) return 1.0;
  if (d >= high) return 0.0;
  const double r = (high - d) / (high - low);  // 0 at αε, 1 at ε
  return r * r * r * (10.0 + r * (-15.0 + 6.0 * r));
}

bool FiveBarController::inverseDynamics(const FiveBarDesired& d, Joints& torque) const {
  Joints q;
  if (!d.position.allFinite() || !kinematics_.inverse(d.position, q)) return false;
  if (std::abs(kinematics_.delta(d.position, q)) < settings_.epsilon) return false;
  const five_bar::Jacobians j = kinematics_.jacobians(d.position, q);
  const Joints q_dot = j.j_inv * d.velocity;
  const Joints q_ddot =
      -j.b.inverse() *
      (j.a * d.acceleration + kinematics_.velocityProduct(d.position, q, d.velocity, q_dot));
  // τ = M_q q̈ + c_q + J_inv⁻ᵀ M_x ẍ, J_inv⁻ᵀ = −Bᵀ A⁻ᵀ.
  const Eigen::Matrix2d a_inv = j.a.inverse();
  for (int i = 0; i < 2; ++i)
    torque[i] = settings_.motor_inertia[i] * q_ddot[i] + settings_.viscous[i] * q_dot[i] +
                settings_.coulomb[i] * friction::smoothSign(q_dot[i], settings_.friction_smoothing);
  torque -= j.b.transpose() * a_inv.transpose() * (settings_.platform_mass * d.acceleration);
  return torque.allFinite();
}

bool FiveBarController::reset(const Joints& measured, int mode) {
  Point c;
  if (!kinematics_.forward(measured, mode, c)) return false;
  out_ = FiveBarControlOutput{};
  out_.estimate = c;
  coast_cycles_ = 0;
  coast_spent_ = false;
  out_.assembly_mode = mode >= 0 ? 1 : -1;
  last_measured_ = measured;
  return true;
}

const FiveBarControlOutput& FiveBarController::step(const Joints& measured,
                                                    const FiveBarDesired& desired) {
  FiveBarControlOutput& o = out_;
  o.velocity = (measured - last_measured_) / period_;
  last_measured_ = measured;

  // Platform estimate: the assembly mode whose C is nearest the prediction. Near the Type 2
  // singularity the forward kinematics with nominal lengths amplifies a length error Δ into a
  // gap: a chain compressed by Δ = 2 µm leaves no solution within √(2lΔ) ≈ 0.6 mm of the line;
  // both branches stop short of it, slow down and turn back whether the platform went through
  // or bounced back — the encoders cannot tell the two apart there. So while the branches are
  // closer than the zone, the tracker trusts the platform's momentum: it coasts with the
  // planned velocity (the setpoint's, which the platform follows to a millimetre; the measured
  // branch's own velocity is what the gap distorts, and a decelerating platform would be
  // overtaken by its entry velocity), and the other branch becomes the nearest
  // once the coasting point has passed the line. A platform that really bounced back inside
  // the zone is then taken as crossed: the encoders cannot say.
  // The measured elbows, computed once for every use below (their trigonometry dominates).
  const five_bar::Elbows elbows = kinematics_.elbows(measured);
  o.measured_elbows = elbows;
  const double half_span = 0.5 * (elbows.d - elbows.b).norm();
  const double l = kinematics_.model().link_length;
  const double branch_half_gap = std::sqrt(std::max(0.0, l * l - half_span * half_span));
  const bool in_zone = branch_half_gap < settings_.mode_zone_half_width;
  if (!in_zone) coast_spent_ = false;
  // Only along a moving setpoint: one at rest (holding, a stop that ended inside the zone, the
  // drives off) says nothing of where the platform goes, and coasting on a remembered velocity
  // would carry the estimate across the line while the robot stands still — so there the
  // tracker is the plain nearest-branch one.
  const bool planned = desired.velocity.allFinite() && desired.velocity.norm() > 1e-3;
  const bool coasting = in_zone && planned && !coast_spent_;
  if (coasting && !o.coasting) {
    coast_point_ = o.estimate;
    coast_cycles_ = 0;
  }
  const Point followed = o.estimate + o.estimate_velocity * period_;
  if (coasting) {
    coast_point_ += desired.velocity * period_;
    // Never behind the measured branch's own prediction: where the branch goes on (a rigid
    // loop, exact kinematics) the tracker follows it as outside the zone; it coasts only where
    // the branch stalls.
    if ((followed - coast_point_).dot(desired.velocity) > 0.0) coast_point_ = followed;
    if (++coast_cycles_ >= static_cast<int>(settings_.mode_coast_time / period_))
      coast_spent_ = true;
  }
  o.coasting = coasting;
  const Point predicted = coasting ? coast_point_ : followed;
  Point c;
  int mode = o.assembly_mode;
  Joints q_d;
  if (!measured.allFinite() || !desired.position.allFinite() || !desired.velocity.allFinite() ||
      !desired.acceleration.allFinite() ||
      !kinematics_.forwardNearest(measured, elbows, predicted, c, mode,
                                  settings_.stretch_tolerance) ||
      !kinematics_.inverse(desired.position, q_d)) {
    o.valid = false;
    o.applied.setZero();
    o.torque.setZero();
    o.saturated = false;
    return o;
  }
  const double filter = period_ / (settings_.velocity_filter_time + period_);
  o.estimate_velocity += filter * ((c - o.estimate) / period_ - o.estimate_velocity);
  o.estimate = c;
  o.assembly_mode = mode;
  o.delta = kinematics_.delta(c, elbows);
  o.sigma = sigmaOf(o.delta);

  // Desired joint motion: q̇_d = J_inv ẋ_d, q̈_d = −B⁻¹ (A ẍ_d + Ȧẋ_d + Ḃq̇_d).
  const five_bar::Elbows elbows_d = kinematics_.elbows(q_d);
  const five_bar::Jacobians jd = kinematics_.jacobians(desired.position, q_d, elbows_d);
  o.q_desired = q_d;
  o.q_dot_desired = jd.j_inv * desired.velocity;
  o.q_ddot_desired =
      -jd.b.inverse() *
      (jd.a * desired.acceleration +
       kinematics_.velocityProduct(desired.position, elbows_d, desired.velocity, o.q_dot_desired));

  o.error = measured - q_d;
  const Joints velocity_error = o.velocity - o.q_dot_desired;
  const Joints u = o.q_ddot_desired - kv_ * velocity_error - kp_ * o.error;
  const Eigen::Vector2d m_q(settings_.motor_inertia[0], settings_.motor_inertia[1]);
  Joints c_q;
  for (int i = 0; i < 2; ++i)
    c_q[i] =
        settings_.viscous[i] * o.velocity[i] +
        settings_.coulomb[i] * friction::smoothSign(o.velocity[i], settings_.friction_smoothing);
  o.tau_simplified = m_q.cwiseProduct(u) + c_q;

  // G = Q diag(1, 1 − σ) Qᵀ from J_invᵀ = P Σ Qᵀ.
  const five_bar::Jacobians j = kinematics_.jacobians(c, measured, elbows);
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(j.j_inv.transpose(), Eigen::ComputeFullV);
  o.smallest_singular_value = svd.singularValues()[1];
  const Eigen::Vector2d weakest = svd.matrixV().col(1);
  const Eigen::Matrix2d g = Eigen::Matrix2d::Identity() - o.sigma * weakest * weakest.transpose();
  o.tau_cancelling = g * o.tau_simplified + (Eigen::Matrix2d::Identity() - g) * eta_;

  if (o.sigma < 1.0) {
    // ẋ consistent with q̇ (A is invertible here), then τ = M_q u + c_q − Bᵀ A⁻ᵀ M_x ẍ_u.
    const Eigen::Matrix2d a_inv = j.a.inverse();
    const Point x_dot = -a_inv * j.b * o.velocity;
    const Point x_ddot_u =
        -a_inv * (j.b * u + kinematics_.velocityProduct(c, elbows, x_dot, o.velocity));
    o.tau_general = o.tau_simplified -
                    j.b.transpose() * a_inv.transpose() * (settings_.platform_mass * x_ddot_u);
  } else {
    o.tau_general.setZero();
  }
  o.torque = (1.0 - o.sigma) * o.tau_general + o.sigma * o.tau_cancelling;
  const double limit = settings_.torque_limit;
  o.applied = o.torque.cwiseMax(-limit).cwiseMin(limit);
  o.saturated = o.torque.cwiseAbs().maxCoeff() > limit;
  o.valid = o.applied.allFinite();
  if (!o.valid) o.applied.setZero();
  return o;
}

}  // namespace nacelle::control
