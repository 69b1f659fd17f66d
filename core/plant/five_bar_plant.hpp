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
// smoothed Coulomb friction (plant/friction.hpp); horizontal plane. RK4 sub-steps, then (q, x) and (q̇, ẋ) are
// projected back onto the constraint along the least-norm direction of [B A].
//
// Nothing here knows about the controller, η or σ.

#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::plant {

struct FiveBarPlantParameters {
  double motor_inertia[2] = {0.0137, 0.0145};  ///< kg·m² (paper eq. 28)
  double coulomb[2] = {0.30, 0.37};            ///< N·m (paper eq. 28)
  double platform_mass = 0.51;                 ///< kg at C (paper eq. 28)
  double torque_limit = 8.0;                   ///< N·m
  double coulomb_smoothing = 0.01;             ///< rad/s over which friction changes sign
  int substeps = 10;
  double encoder_resolution = 0.0;  ///< rad per count (0: exact)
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
  void setState(const FiveBarState& state) { state_ = state; }

  /// One period with the torque command held (N·m, saturated at ±limit). False if the state
  /// became non-finite or the constraint could not be restored (a Type 1 singularity).
  bool step(const five_bar::Joints& torque);

  const FiveBarState& state() const { return state_; }
  /// Measured motor angles (encoder quantisation applied).
  five_bar::Joints measuredAngles() const;
  double kineticEnergy() const;
  /// |h(x, q)| (m²): how well the loop closes.
  double constraintError() const;
  const five_bar::FiveBarKinematics& kinematics() const { return kinematics_; }
  const FiveBarPlantParameters& parameters() const { return parameters_; }

 private:
  struct Rates {
    five_bar::Joints q_ddot;
    five_bar::Point x_ddot;
  };
  Rates accelerations(const FiveBarState& s, const five_bar::Joints& torque) const;
  bool project(FiveBarState& s) const;

  five_bar::FiveBarKinematics kinematics_;
  FiveBarPlantParameters parameters_;
  double period_;
  FiveBarState state_;
};

}  // namespace nacelle::plant
