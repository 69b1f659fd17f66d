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

#include <Eigen/Core>

#include "robots/archi/archi_kinematics.hpp"

namespace nacelle::archi {

/// Everything one evaluation of the equations of motion needs, computed together so the
/// trigonometry and square roots are paid once (the plant evaluates them 17 times a cycle).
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

  /// Drive accelerations q̈ (m/s², 4) of a nacelle motion.
  DriveVector driveAcceleration(const Pose& pose, const Pose& velocity,
                                const Pose& acceleration) const;

  /// Fills `terms` at a pose and velocity; false (terms untouched) if the pose is unreachable.
  bool motionTerms(const Pose& pose, const Pose& velocity, MotionTerms& terms) const;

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

  /// ½ ẋᵀ (M_x + J_mᵀ M_q J_m) ẋ (J).
  double kineticEnergy(const Pose& pose, const Pose& velocity) const;

  const ArchiKinematics& kinematics() const { return kinematics_; }

 private:
  ArchiKinematics kinematics_;
  Eigen::Matrix3d nacelle_mass_;
  double drive_mass_;
};

}  // namespace nacelle::archi
