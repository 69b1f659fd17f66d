// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Inverse kinematics and the velocity Jacobians of ARCHI (paper section II.2).
//
// Frames: all four drives slide along the base x axis; drive i sits at (q_i, 0). The nacelle
// centre is C = (x, y), its axis u = (cos θ, sin θ); its joints are B12 = C − d·u (arms of
// drives 1, 2) and B34 = C + d·u (arms of drives 3, 4). With s = sqrt(L² − y_B²):
//   q1 = x12 − s1, q2 = x12 + s1, q3 = x34 − s2, q4 = x34 + s2.

#include <Eigen/Core>

#include "robots/archi/archi_model.hpp"
#include "robots/archi/archi_types.hpp"
#include "robots/archi/normal_matrix.hpp"

namespace nacelle::archi {

/// The joint points of the nacelle for a pose (m, base frame).
struct JointPoints {
  Eigen::Vector2d b12;
  Eigen::Vector2d b34;
};

/// The paper's velocity equation J_v v = J_q q̇, v = (ẋ12, ẏ12, ẋ34, ẏ34).
struct VelocityEquation {
  Eigen::Matrix4d jv;  ///< ∂(constraints)/∂v
  Eigen::Matrix4d jq;  ///< ∂(constraints)/∂q̇, diagonal (±s1, ±s2)
};

/// J_m = J_q⁻¹ J_v G and the factors the statics use.
struct JacobianParts {
  Eigen::Matrix<double, 4, 3> g;  ///< v = G ẋ
  Eigen::Matrix2d pair12;         ///< K_1: (q̇1, q̇2) = K_1 (ẋ12, ẏ12)
  Eigen::Matrix2d pair34;         ///< K_2: (q̇3, q̇4) = K_2 (ẋ34, ẏ34)
  Eigen::Matrix4d jf;             ///< J_f: J_f (f1, f2) = (W, (f1 − f2)·u)
  DriveJacobian jm;               ///< J_m = J_q⁻¹ J_v G (4×3)
};

class ArchiKinematics {
 public:
  explicit ArchiKinematics(const ArchiModel& model) : model_(model) {}

  const ArchiModel& model() const { return model_; }

  JointPoints jointPoints(const Pose& pose) const;

  /// Drive positions q (m, 4) of a pose. Returns false, leaving q untouched, when an arm cannot
  /// reach (|y_B| ≥ L).
  bool inverse(const Pose& pose, DriveVector& q) const;

  /// Drive positions and J_m together, sharing the trigonometry (the forward kinematics needs
  /// both at every iterate). Same contract as inverse().
  bool inverse(const Pose& pose, DriveVector& q, DriveJacobian& jm) const;
  /// The same with cos θ and sin θ of the pose already computed.
  bool inverse(const Pose& pose, double cos_theta, double sin_theta, DriveVector& q,
               DriveJacobian& jm) const;

  /// J_m at a reachable pose (4×3: m/m, m/m, m/rad).
  DriveJacobian jacobian(const Pose& pose) const;

  /// J_m and all its factors at a reachable pose.
  JacobianParts jacobianParts(const Pose& pose) const;
  /// The same with cos θ and sin θ of the pose already computed (the controller's forward
  /// kinematics did, at the very same pose).
  JacobianParts jacobianParts(const Pose& pose, double cos_theta, double sin_theta) const;
  /// The same from J_m at the pose already computed too (the forward kinematics' last
  /// iterate): each pair's slope is read from J_m, so no roots and no divisions.
  JacobianParts jacobianParts(const DriveJacobian& jm, double cos_theta, double sin_theta) const;
  /// J_v and J_q at a reachable pose.
  VelocityEquation velocityEquation(const Pose& pose) const;

  /// Least-squares nacelle velocity from drive velocities, ẋ = J_m⁺ q̇ (paper eq. 2);
  /// (m/s, m/s, rad/s) from m/s.
  static Pose nacelleVelocity(const DriveJacobian& jm, const DriveVector& drive_velocity);
  /// The same with J_mᵀJ_m already factorised.
  static Pose nacelleVelocity(const NormalMatrix& normal, const DriveJacobian& jm,
                              const DriveVector& drive_velocity);

 private:
  ArchiModel model_;
};

}  // namespace nacelle::archi
