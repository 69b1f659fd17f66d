// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The DexTAR controller (paper seeds/002, section 3), one step per control cycle (1 kHz):
// the multi-model computed torque law that crosses a Type 2 singularity with the overconstraint
// cancelled.
//
//   u  = q̈_d − K_v (q̇ − q̇_d) − K_p (q − q_d)              (eq. 19, sign as in DESIGN.md)
//   τ  = M u + c, M = M_q + J_inv⁻ᵀ M_x J_inv⁻¹              (eq. 20, the general model)
//   τ′ = M_q u + c_q                                          (eq. 23, the simplified model)
//   τ* = G τ′ + (I − G) η, G = J_invᵀ⁺ J_invᵀ                (eqs. 26 and 12)
//   τ_f = (1 − σ) τ + σ τ*                                    (eq. 27)
//
// σ(δ) is 1 for |δ| < ε, 0 for |δ| ≥ αε and a quintic smoothstep between. G comes from the SVD
// of J_invᵀ = P Σ Qᵀ as Q diag(1, 1 − σ) Qᵀ: the pseudo-inverse's smallest singular value is
// faded out as σ rises (section 3.3), so G is the identity far away, the projector onto the
// controllable directions inside |δ| < ε, and continuous in between. η is the overconstraint
// of the general solution (eq. 12): 0 in use, non-zero only for experiments.
//
// The general model is evaluated only where σ < 1: there |δ| ≥ ε keeps A invertible. It is
// computed as τ = M_q u + c_q − Bᵀ A⁻ᵀ M_x ẍ_u with ẍ_u = −A⁻¹ (B u + Ȧẋ + Ḃq̇), the same as
// eq. 17 without forming J_inv⁻¹.
//
// The platform position is forward kinematics of the measured q, in the assembly mode nearest
// a prediction from the last estimate and its (low-passed) velocity; that is how the mode is
// tracked through a crossing. q̇ is the backward difference of the measured q.
//
// RT-safe: step() allocates nothing and never throws. The model is the controller's own.

#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::control {

using five_bar::Joints;
using five_bar::Point;

struct FiveBarControlSettings {
  double rate = 1000.0;  ///< Hz
  /// The identified model (paper eq. 28).
  double motor_inertia[2] = {0.0137, 0.0145};  ///< zz_1R, zz_2R (kg·m²)
  double coulomb[2] = {0.30, 0.37};            ///< fs_1, fs_2 (N·m)
  /// N·m·s/rad; the paper's model has none (not essential on its DexTAR), an identified one may.
  double viscous[2] = {0.0, 0.0};
  double platform_mass = 0.51;       ///< m_R (kg)
  double friction_smoothing = 0.05;  ///< rad/s over which the friction model changes sign
  double natural_frequency = 10.0;   ///< Hz, of the joint error dynamics
  double damping_ratio = 1.0;
  double epsilon = 0.05;                ///< |δ| below which only τ* is used
  double alpha = 4.0;                   ///< τ alone from |δ| ≥ αε
  double torque_limit = 8.0;            ///< N·m, commands are clamped to it
  double velocity_filter_time = 0.005;  ///< s, low-pass of the platform velocity estimate
  /// Elbows read up to this fraction beyond two links apart (a loop stretched under tension)
  /// give the singular point rather than no estimate: 1 % of 2l, ten times the stretch of the
  /// stiffness budget's chains under the largest tension the motors can make.
  double stretch_tolerance = 0.01;
  /// Assembly-mode tracking across the singular line: while the two forward-kinematics
  /// branches are less than twice this apart (m) and the setpoint moves, the tracker coasts
  /// with the setpoint's velocity, for at most mode_coast_time (s); 0: never (the nearest
  /// branch to a velocity prediction only). See FiveBarController::step.
  double mode_zone_half_width = 0.01;
  double mode_coast_time = 0.1;
};

struct FiveBarDesired {
  Point position = Point::Zero(), velocity = Point::Zero(), acceleration = Point::Zero();
};

struct FiveBarControlOutput {
  Point estimate = Point::Zero();           ///< x̂ from the measured q (m)
  Point estimate_velocity = Point::Zero();  ///< low-passed (m/s)
  int assembly_mode = 1;                    ///< the tracked one, sign of δ
  double delta = 0.0;                       ///< δ at (x̂, q)
  double sigma = 0.0;                       ///< the blend weight of τ*
  double smallest_singular_value = 0.0;     ///< of J_invᵀ at (x̂, q) (rad/m)
  Joints q_desired = Joints::Zero(), q_dot_desired = Joints::Zero(),
         q_ddot_desired = Joints::Zero();
  Joints velocity = Joints::Zero();  ///< q̇ estimate (rad/s)
  /// The elbows of the measured q this cycle (m): for a record that needs them too, whose
  /// trigonometry would otherwise be paid twice.
  five_bar::Elbows measured_elbows{Point::Zero(), Point::Zero()};
  Joints error = Joints::Zero();           ///< q − q_d (rad)
  Joints tau_general = Joints::Zero();     ///< τ, eq. 20 (zero where σ = 1)
  Joints tau_simplified = Joints::Zero();  ///< τ′, eq. 23
  Joints tau_cancelling = Joints::Zero();  ///< τ*, eqs. 26/12
  Joints torque = Joints::Zero();          ///< τ_f, eq. 27, before the limit
  Joints applied = Joints::Zero();         ///< τ_f clamped to ±limit: what is sent (N·m)
  bool saturated = false;                  ///< some |τ_f| exceeded the limit
  bool coasting = false;  ///< the mode tracker is coasting across the singularity's gap
  bool valid = false;     ///< false: q or the setpoint has no kinematic solution; applied is zero
};

class FiveBarController {
 public:
  FiveBarController(const five_bar::FiveBarModel& model, const FiveBarControlSettings& settings);

  /// Start from rest at the measured q in assembly mode `mode`. False when q has no solution.
  bool reset(const Joints& measured, int mode);

  /// One control cycle. RT thread.
  const FiveBarControlOutput& step(const Joints& measured, const FiveBarDesired& desired);

  /// η of eq. 12 (N·m); 0 cancels the overconstraint.
  void setOverconstraint(const Joints& eta) { eta_ = eta; }
  const Joints& overconstraint() const { return eta_; }
  void setGains(double natural_frequency, double damping_ratio);
  /// ε and α of the blend; false (and nothing changed) unless 0 < ε < 1 and α > 1.
  bool setBlend(double epsilon, double alpha);

  /// The general model's torque for following `desired` exactly (no error, friction by the
  /// desired velocity): what a planned motion will ask. False where it has no solution (out of
  /// reach, or too near the Type 2 singularity for the general model: |δ| < ε).
  bool inverseDynamics(const FiveBarDesired& desired, Joints& torque) const;

  /// σ(|δ|) for the current ε and α.
  double sigmaOf(double delta) const;
  const FiveBarControlSettings& settings() const { return settings_; }
  const FiveBarControlOutput& output() const { return out_; }
  const five_bar::FiveBarKinematics& kinematics() const { return kinematics_; }

 private:
  five_bar::FiveBarKinematics kinematics_;
  FiveBarControlSettings settings_;
  double period_;
  double kp_ = 0.0, kv_ = 0.0;
  Joints eta_ = Joints::Zero();
  Joints last_measured_ = Joints::Zero();
  Point coast_point_ = Point::Zero();  ///< m
  int coast_cycles_ = 0;
  bool coast_spent_ = false;  ///< coasted for mode_coast_time without leaving the zone
  FiveBarControlOutput out_;
};

}  // namespace nacelle::control
