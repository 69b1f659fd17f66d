// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/archi_regressor.hpp"

#include "robots/friction.hpp"

namespace nacelle::identification {

bool ArchiRegressor::rows(const archi::Pose& pose, const archi::Pose& velocity,
                          const archi::Pose& acceleration, ArchiRegressorRows& y) const {
  archi::MotionTerms t;
  if (!dynamics_.motionTerms(pose, velocity, t)) return false;
  const archi::DriveVector q_ddot = t.jm * acceleration + t.bias;
  y.setZero();
  y(0, kTranslatingMass) = acceleration.x();
  y(1, kTranslatingMass) = acceleration.y();
  y(2, kRotatingInertia) = acceleration.z();
  for (int i = 0; i < archi::kDriveCount; ++i) {
    // Drive i's force reaches the nacelle through row i of J_m.
    const auto reach = t.jm.row(i).transpose();
    y.col(kDriveMass + i) = reach * q_ddot[i];
    y.col(kViscousFriction + i) = reach * t.drive_velocity[i];
    // The plant's and the controller's smoothed sign, so the model is the one they share.
    y.col(kCoulombFriction + i) = reach * friction::smoothSign(t.drive_velocity[i]);
  }
  return true;
}

bool ArchiRegressor::rows(const archi::Pose& pose, const archi::Pose& velocity,
                          const archi::Pose& acceleration, const archi::DriveVector& force,
                          ArchiRegressorRows& y, Eigen::Vector3d& wrench) const {
  if (!rows(pose, velocity, acceleration, y)) return false;
  wrench = dynamics_.kinematics().jacobian(pose).transpose() * force;
  return true;
}

}  // namespace nacelle::identification
