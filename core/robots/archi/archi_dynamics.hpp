// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Rigid-body dynamics of ARCHI in nacelle coordinates x = (x, y, θ).
//
// Masses: the nacelle (mass m_n, inertia I about C), four carriages m_c moving with q, and each
// arm lumped half at its carriage and half at its joint point B (so each B carries one arm
// mass m_a). The mechanism moves in a horizontal plane: no gravity. Kinetic energy
//   T = ½ ẋᵀ M_x ẋ + ½ q̇ᵀ M_q q̇,  q̇ = J_m ẋ,
// with M_x = diag(m_n + 2 m_a, m_n + 2 m_a, I + 2 m_a d²) constant (the joint points ride on the
// rigid nacelle) and M_q = (m_c + m_a/2) I₄. Lagrange's equations give
//   (M_x + J_mᵀ M_q J_m) ẍ = J_mᵀ (F − M_q J̇_m ẋ),
// F the net drive forces (N, 4) on the carriages.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "robots/archi/archi_kinematics.hpp"

namespace nacelle::archi {

/// Everything one evaluation of the equations of motion needs, computed together so the
/// trigonometry and square roots are paid once (the plant evaluates them at every RK4 stage).
struct MotionTerms {
  DriveVector q;               ///< drive positions (m)
  DriveJacobian jm;            ///< J_m
  DriveVector drive_velocity;  ///< q̇ = J_m ẋ (m/s)
  DriveVector bias;            ///< J̇_m ẋ (m/s²)
};

class ArchiDynamics {
 public:
  explicit ArchiDynamics(const ArchiModel& model);

  /// M_x: nacelle and joint-point masses (kg, kg, kg·m²).
  const Eigen::Matrix3d& nacelleMass() const { return nacelle_mass_; }
  /// Moving mass of each drive, carriage plus half an arm (kg).
  double driveMass() const { return drive_mass_; }

  /// M_x + J_mᵀ M_q J_m (3×3), the inertia the drives see at the nacelle.
  Eigen::Matrix3d taskMass(const DriveJacobian& jm) const;

  /// J̇_m ẋ (m/s², 4): the drive accelerations at zero nacelle acceleration, q̈ = J_m ẍ + J̇_m ẋ.
  DriveVector driveAccelerationBias(const Pose& pose, const Pose& velocity) const;
  /// The same with cos θ and sin θ of the pose already computed.
  DriveVector driveAccelerationBias(const Pose& pose, const Pose& velocity, double cos_theta,
                                    double sin_theta) const;

  /// Drive accelerations q̈ (m/s², 4) of a nacelle motion.
  DriveVector driveAcceleration(const Pose& pose, const Pose& velocity,
                                const Pose& acceleration) const;

  /// Fills `terms` at a pose and velocity; false (terms untouched) if the pose is unreachable.
  bool motionTerms(const Pose& pose, const Pose& velocity, MotionTerms& terms) const;
  /// The same with cos θ and sin θ of the pose already computed.
  bool motionTerms(const Pose& pose, const Pose& velocity, double cos_theta, double sin_theta,
                   MotionTerms& terms) const;

  /// ẍ (m/s², m/s², rad/s²) under net drive forces F (N, 4), from precomputed terms.
  Pose acceleration(const MotionTerms& terms, const DriveVector& force) const;

  /// (M_x + J_mᵀ M_q J_m)⁻¹ at `terms`: computed once for several forces at one state.
  Eigen::Matrix3d massInverse(const MotionTerms& terms) const;
  /// acceleration(terms, force) with massInverse(terms) already computed: the same numbers.
  Pose acceleration(const MotionTerms& terms, const Eigen::Matrix3d& mass_inverse,
                    const DriveVector& force) const;

  /// ẍ (m/s², m/s², rad/s²) under net drive forces F (N, 4).
  Pose forwardDynamics(const Pose& pose, const Pose& velocity, const DriveVector& force) const;

  /// The wrench W = (M_x + J_mᵀM_qJ_m) ẍ + J_mᵀ M_q J̇_m ẋ (N, N, N·m) that the drive forces must
  /// produce, J_mᵀ F = W, for the motion (pose, velocity, acceleration).
  Wrench inverseDynamics(const Pose& pose, const Pose& velocity, const Pose& acceleration) const;
  /// The same with jm = kinematics().jacobian(pose) already computed.
  Wrench inverseDynamics(const DriveJacobian& jm, const Pose& pose, const Pose& velocity,
                         const Pose& acceleration) const;
  /// The same with cos θ and sin θ of the pose computed too.
  Wrench inverseDynamics(const DriveJacobian& jm, const Pose& pose, const Pose& velocity,
                         const Pose& acceleration, double cos_theta, double sin_theta) const;

  /// ½ ẋᵀ (M_x + J_mᵀ M_q J_m) ẋ (J).
  double kineticEnergy(const Pose& pose, const Pose& velocity) const;

  const ArchiKinematics& kinematics() const { return kinematics_; }

 private:
  ArchiKinematics kinematics_;
  Eigen::Matrix3d nacelle_mass_;
  double drive_mass_;
};

// The evaluations the plant makes at every RK4 stage, inline so that its RK4 stage
// compiles into one function (the plant is another library: out of line, each stage paid four
// calls and the round trips of their results through memory).

inline Eigen::Matrix3d ArchiDynamics::taskMass(const DriveJacobian& jm) const {
  return nacelle_mass_ + drive_mass_ * jm.transpose() * jm;
}

inline bool ArchiDynamics::motionTerms(const Pose& pose, const Pose& velocity,
                                       MotionTerms& t) const {
  return motionTerms(pose, velocity, std::cos(pose.z()), std::sin(pose.z()), t);
}

inline bool ArchiDynamics::motionTerms(const Pose& pose, const Pose& velocity, double c, double s,
                                       MotionTerms& t) const {
  // Per pair (B12 = C − d u: sign +1; B34 = C + d u: sign −1), with s = sqrt(L² − y_B²),
  // t = y_B/s: q = x_B ∓ s, and J_m's rows are (1, ±t, ±d sin θ ∓ t d cos θ) (paper eq. 1).
  // Differentiating q twice, the terms without ẍ:
  //   x_B'' ⊃ sign·d cos θ θ̇²,  y_B'' ⊃ sign·d sin θ θ̇²,
  //   s'' ⊃ −ẏ_B² L²/s³ − y_B (y_B'' bias)/s.
  const double l = kinematics_.model().arm_length;
  const double d = kinematics_.model().nacelle_half_width;
  const double w = velocity.z();
  double yb[2], root[2];
  for (int pair = 0; pair < 2; ++pair) {
    const double sign = pair == 0 ? 1.0 : -1.0;
    yb[pair] = pose.y() - sign * d * s;
    const double r = l * l - yb[pair] * yb[pair];
    if (!(r > 0.0)) return false;
    root[pair] = std::sqrt(r);
  }
  for (int pair = 0; pair < 2; ++pair) {
    const double sign = pair == 0 ? 1.0 : -1.0;
    const double xb = pose.x() - sign * d * c;
    // One division a pair: the plant's stages wait on each (a division is a dozen products).
    const double r = root[pair];
    const double inv_r = 1.0 / r;
    const double slope = yb[pair] * inv_r;
    const int first = 2 * pair, second = 2 * pair + 1;
    t.q[first] = xb - root[pair];
    t.q[second] = xb + root[pair];
    t.jm.row(first) << 1.0, slope, sign * d * (s - slope * c);
    t.jm.row(second) << 1.0, -slope, sign * d * (s + slope * c);
    const double yb_dot = velocity.y() - sign * d * c * w;
    const double xb_bias = sign * d * c * w * w;
    const double yb_bias = sign * d * s * w * w;
    const double s_bias = -(yb_dot * yb_dot * l * l * inv_r * inv_r + yb[pair] * yb_bias) * inv_r;
    t.bias[first] = xb_bias - s_bias;
    t.bias[second] = xb_bias + s_bias;
  }
  t.drive_velocity = t.jm * velocity;
  return true;
}

inline Eigen::Matrix3d ArchiDynamics::massInverse(const MotionTerms& t) const {
  // M is symmetric positive definite and 3×3: the closed-form inverse is exact enough and
  // several times cheaper than a factorisation.
  return taskMass(t.jm).inverse();
}

inline Pose ArchiDynamics::acceleration(const MotionTerms& t, const Eigen::Matrix3d& mass_inverse,
                                        const DriveVector& force) const {
  return mass_inverse * (t.jm.transpose() * (force - drive_mass_ * t.bias));
}

}  // namespace nacelle::archi
