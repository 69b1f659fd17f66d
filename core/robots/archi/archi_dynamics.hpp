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

/// (M_x + J_mᵀ M_q J_m)⁻¹, which for ARCHI is block diagonal. Every row of J_m starts with 1,
/// and its other two columns sum to zero over the drives: a pair's rows are (1, ±t, σd(s ∓ tc)),
/// with σ = +1 for B12 and −1 for B34. So J_mᵀJ_m couples x with nothing: a nacelle translation
/// along the rail moves the four carriages alike. The inverse is then 1/m_xx and a 2×2 block
/// in (y, θ), a third of the flops of a general 3×3 and one division.
struct TaskMassInverse {
  double xx = 0.0;                      ///< 1/(m_n + 2m_a + 4m_q)
  double yy = 0.0, yt = 0.0, tt = 0.0;  ///< the (y, θ) block's adjugate
  double inv_det = 0.0;                 ///< 1/det of the (y, θ) block

  /// The adjugate's product and the determinant's division run side by side: in the plant's
  /// stages the acceleration waits on neither in turn.
  Pose operator*(const Wrench& w) const {
    return {xx * w.x(), (yy * w.y() + yt * w.z()) * inv_det, (yt * w.y() + tt * w.z()) * inv_det};
  }
  Eigen::Matrix3d matrix() const {
    Eigen::Matrix3d m;
    m << xx, 0.0, 0.0, 0.0, yy * inv_det, yt * inv_det, 0.0, yt * inv_det, tt * inv_det;
    return m;
  }
};

class ArchiDynamics {
 public:
  explicit ArchiDynamics(const ArchiModel& model);

  /// M_x: nacelle and joint-point masses (kg, kg, kg·m²).
  const Eigen::Matrix3d& nacelleMass() const { return nacelle_mass_; }
  /// Moving mass of each drive, carriage plus half an arm (kg).
  double driveMass() const { return drive_mass_; }

  /// M_x + J_mᵀ M_q J_m (3×3), the inertia the drives see at the nacelle, for ARCHI's J_m
  /// (block diagonal: see TaskMassInverse).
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
  TaskMassInverse massInverse(const MotionTerms& terms) const;
  /// acceleration(terms, force) with massInverse(terms) already computed: the same numbers.
  Pose acceleration(const MotionTerms& terms, const TaskMassInverse& mass_inverse,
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
  double translation_mass_inverse_;  // 1/(m_n + 2m_a + 4m_q), TaskMassInverse::xx everywhere
};

// The evaluations the plant makes at every RK4 stage, inline so that its RK4 stage
// compiles into one function (the plant is another library: out of line, each stage paid four
// calls and the round trips of their results through memory).

inline Eigen::Matrix3d ArchiDynamics::taskMass(const DriveJacobian& jm) const {
  const auto jy = jm.col(1), jt = jm.col(2);
  const double myt = drive_mass_ * jy.dot(jt);
  Eigen::Matrix3d m;
  m << nacelle_mass_(0, 0) + 4.0 * drive_mass_, 0.0, 0.0,              //
      0.0, nacelle_mass_(1, 1) + drive_mass_ * jy.squaredNorm(), myt,  //
      0.0, myt, nacelle_mass_(2, 2) + drive_mass_ * jt.squaredNorm();
  return m;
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
  // Both pairs at once, one in each lane of a packet (sqrt and division included): the
  // plant's stages wait on this chain, and paired it is half the instructions.
  using Pair = Eigen::Array2d;  // (B12, B34)
  const double l = kinematics_.model().arm_length;
  const double d = kinematics_.model().nacelle_half_width;
  const double w = velocity.z();
  const Pair sd(d, -d);  // sign · d
  const Pair yb = pose.y() - sd * s;
  const Pair r = l * l - yb * yb;
  if (!(r(0) > 0.0) || !(r(1) > 0.0)) return false;
  // 1/√r as √r·(1/r): the root and the division run side by side, where 1/√r would wait on
  // the root (the plant's stages wait on this chain).
  const Pair root = r.sqrt();
  const Pair inv_r = root * r.inverse();
  const Pair slope = yb * inv_r;
  const Pair xb = pose.x() - sd * c;
  const Pair q_first = xb - root, q_second = xb + root;
  const Pair turn_first = sd * (s - slope * c), turn_second = sd * (s + slope * c);
  const Pair yb_dot = velocity.y() - sd * c * w;
  const Pair xb_bias = sd * c * w * w;
  const Pair yb_bias = sd * s * w * w;
  const Pair s_bias = -(yb_dot * yb_dot * l * l * inv_r * inv_r + yb * yb_bias) * inv_r;
  const Pair bias_first = xb_bias - s_bias, bias_second = xb_bias + s_bias;
  t.q << q_first(0), q_second(0), q_first(1), q_second(1);
  t.jm.col(0).setOnes();
  t.jm.col(1) << slope(0), -slope(0), slope(1), -slope(1);
  t.jm.col(2) << turn_first(0), turn_second(0), turn_first(1), turn_second(1);
  t.bias << bias_first(0), bias_second(0), bias_first(1), bias_second(1);
  t.drive_velocity = t.jm * velocity;
  return true;
}

inline TaskMassInverse ArchiDynamics::massInverse(const MotionTerms& t) const {
  // The (y, θ) block is symmetric positive definite (M_x is): its closed-form inverse is exact
  // enough and several times cheaper than a factorisation.
  const auto jy = t.jm.col(1), jt = t.jm.col(2);
  const double myy = nacelle_mass_(1, 1) + drive_mass_ * jy.squaredNorm();
  const double myt = drive_mass_ * jy.dot(jt);
  const double mtt = nacelle_mass_(2, 2) + drive_mass_ * jt.squaredNorm();
  return {translation_mass_inverse_, mtt, -myt, myy, 1.0 / (myy * mtt - myt * myt)};
}

inline Pose ArchiDynamics::acceleration(const MotionTerms& t, const TaskMassInverse& mass_inverse,
                                        const DriveVector& force) const {
  // J_mᵀ v, its first column all ones.
  const DriveVector v = force - drive_mass_ * t.bias;
  return mass_inverse * Wrench(v.sum(), t.jm.col(1).dot(v), t.jm.col(2).dot(v));
}

}  // namespace nacelle::archi
