// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated DexTAR: the full constrained dynamics of the five-bar in (q, x) with Lagrange
// multipliers, so that it stays well posed through a Type 2 singularity (where the reduced
// model τ = M(q) q̈ + c degenerates): with h(x, q) = 0 the loop closure, A = ∂h/∂x, B = ∂h/∂q,
//
//   [ M_q   0   −Bᵀ ] [ q̈ ]   [ τ − c_q        ]
//   [ 0    M_x  −Aᵀ ] [ ẍ ] = [ 0              ]
//   [ B     A    0  ] [ λ ]   [ −(Ȧ ẋ + Ḃ q̇) ]
//
// which is invertible whenever [B A] has full rank, i.e. away from Type 1 singularities.
// Masses from the paper's identified model (eq. 28): motor-side inertias, a point mass at C;
// smoothed Coulomb friction (robots/friction.hpp) and a viscous one (0 in the paper's model,
// which found it non-essential; a lab's motor may have one); horizontal plane. RK4 sub-steps, then
// (q, x) and (q̇, ẋ) are projected back onto the constraint along the least-norm direction of [B A].
//
// Loop compliance (loop_stiffness > 0): each distal chain — link, the two passive joints, the
// proximal link's bending and the motor's shaft, lumped in series (resources/robots/dextar.yaml)
// — is instead a spring of rest length l and stiffness k along B→C (D→C), with a little
// structural damping. The loop is then not a constraint but four free coordinates (q, x):
//
//   M_x ẍ = −Σ T_i u_i,   I_i q̈_i = τ_i − f_i + T_i u_i · ∂B_i/∂q_i,
//   T_i = k (|C − B_i| − l) + c d|C − B_i|/dt   (tension positive, u_i the unit vector B_i→C),
//
// which stays well posed everywhere. A compressed chain is shorter than l, so the platform's
// true place differs from the forward kinematics of the encoders with nominal lengths, and at
// the Type 2 singularity a compression makes the platform unstable across the links (negative
// geometric stiffness −ΣN_i/l): the physics the paper's blocked crossing asks for. The fastest
// mode (√(k(2/m + l²/I)), ≈ 2 kHz rad/s at the budget's k) sets the sub-steps: at least enough
// for h·ω ≤ 0.3, raised from `substeps` automatically.
//
// Nothing here knows about the controller, η or σ.

#include <array>

#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::plant {

struct FiveBarPlantParameters {
  double motor_inertia[2] = {0.0137, 0.0145};  ///< kg·m² (paper eq. 28)
  double coulomb[2] = {0.30, 0.37};            ///< N·m (paper eq. 28)
  double viscous[2] = {0.0, 0.0};              ///< N·m·s/rad
  double platform_mass = 0.51;                 ///< kg at C (paper eq. 28)
  double torque_limit = 8.0;                   ///< N·m
  double coulomb_smoothing = 0.01;             ///< rad/s over which friction changes sign
  int substeps = 10;
  double encoder_resolution = 0.0;  ///< rad per count (0: exact)
  /// Series stiffness of each distal chain along its axis (N/m); 0: rigid links, the
  /// constrained dynamics above.
  double loop_stiffness = 0.0;
  /// Damping ratio of the platform's axial mode on those springs (with loop_stiffness).
  double loop_damping_ratio = 0.0;
};

struct FiveBarState {
  five_bar::Joints q = five_bar::Joints::Zero(), q_dot = five_bar::Joints::Zero();
  five_bar::Point x = five_bar::Point::Zero(), x_dot = five_bar::Point::Zero();
};

class FiveBarPlant {
 public:
  FiveBarPlant(const five_bar::FiveBarModel& model, const FiveBarPlantParameters& parameters,
               double period);

  /// At rest at `c` in the model's working mode (the assembly mode is the one C lies in);
  /// false if C is out of reach.
  bool reset(const five_bar::Point& c);
  /// Start from an arbitrary consistent state (tests).
  void setState(const FiveBarState& state) {
    state_ = state;
    keepElbows();
  }

  /// One period with the torque command held (N·m, saturated at ±limit). False if the state
  /// became non-finite or the constraint could not be restored (a Type 1 singularity).
  bool step(const five_bar::Joints& torque);

  const FiveBarState& state() const { return state_; }
  /// The elbows of state().q (m), kept from the step that reached it: the next step's first
  /// stage starts from them, and a record needs them too.
  const five_bar::Elbows& stateElbows() const { return elbows_; }
  /// Measured motor angles (encoder quantisation applied).
  five_bar::Joints measuredAngles() const;
  double kineticEnergy() const;
  /// Elastic energy in the compliant chains (J); 0 for rigid links.
  double elasticEnergy() const;
  /// |h(x, q)| (m²): how well the loop closes with nominal lengths (with compliance, how far
  /// the chains are compressed or stretched).
  double constraintError() const;
  /// |C − B| and |C − D| (m): l, or l − N/k under a compression N with compliance.
  Eigen::Vector2d chainLengths() const;
  /// Tension along each chain (N, negative: compression); 0 for rigid links.
  Eigen::Vector2d chainTensions() const;
  /// The same with the elbows of state().q already computed.
  Eigen::Vector2d chainTensions(const five_bar::Elbows& elbows) const;
  bool compliant() const { return parameters_.loop_stiffness > 0.0; }
  /// RK4 sub-steps per period actually used.
  int substeps() const { return substeps_; }
  const five_bar::FiveBarKinematics& kinematics() const { return kinematics_; }
  const FiveBarPlantParameters& parameters() const { return parameters_; }

 private:
  struct Rates {
    five_bar::Joints q_ddot;
    five_bar::Point x_ddot;
  };
  Rates accelerations(const FiveBarState& s, const five_bar::Joints& torque) const;
  Rates compliantAccelerations(const FiveBarState& s, const five_bar::Joints& torque) const {
    return compliantAccelerations(s, kinematics_.elbows(s.q), torque);
  }
  /// The same with `e` = the elbows of s.q already computed.
  Rates compliantAccelerations(const FiveBarState& s, const five_bar::Elbows& e,
                               const five_bar::Joints& torque) const;
  Eigen::Vector2d tensions(const FiveBarState& s) const;
  /// The same with the elbows of s.q already computed.
  Eigen::Vector2d tensions(const FiveBarState& s, const five_bar::Elbows& elbows) const;
  /// Tension of one chain C − B_i of `length`, its elbow moving at q̇_i ∂B_i/∂q_i.
  double tension(const five_bar::Point& chain, double length, const five_bar::Point& d_elbow,
                 double q_dot, const five_bar::Point& x_dot) const {
    const double l = kinematics_.model().link_length, k = parameters_.loop_stiffness;
    const five_bar::Point elbow_velocity = q_dot * d_elbow;
    const double stretch_rate = chain.dot(x_dot - elbow_velocity) / length;
    return k * (length - l) + loop_damping_ * stretch_rate;
  }
  bool project(FiveBarState& s) const;
  /// The trigonometry and elbows of state_.q, from libm.
  void keepElbows() {
    trig_ = {units::CosSin{std::cos(state_.q[0]), std::sin(state_.q[0])},
             units::CosSin{std::cos(state_.q[1]), std::sin(state_.q[1])}};
    elbows_ = kinematics_.elbows(trig_[0], trig_[1]);
  }

  five_bar::FiveBarKinematics kinematics_;
  FiveBarPlantParameters parameters_;
  double period_;
  int substeps_;
  double loop_damping_ = 0.0;  ///< N·s/m
  FiveBarState state_;
  five_bar::Elbows elbows_{five_bar::Point::Zero(), five_bar::Point::Zero()};  // of state_.q
  std::array<units::CosSin, 2> trig_{};                                        // of state_.q
};

}  // namespace nacelle::plant
