// SPDX-License-Identifier: GPL-3.0-or-later
#include "robots/archi/archi_dynamics.hpp"

#include <cmath>

#include <Eigen/LU>

namespace nacelle::archi {

ArchiDynamics::ArchiDynamics(const ArchiModel& model) : kinematics_(model) {
  const double d = model.nacelle_half_width;
  const double translating = model.nacelle_mass + 2.0 * model.arm_mass;
  nacelle_mass_ = Eigen::Vector3d(translating, translating,
                                  model.nacelle_inertia + 2.0 * model.arm_mass * d * d)
                      .asDiagonal();
  drive_mass_ = model.carriage_mass + 0.5 * model.arm_mass;
  translation_mass_inverse_ = 1.0 / (translating + 4.0 * drive_mass_);
}

Pose ArchiDynamics::acceleration(const MotionTerms& t, const DriveVector& force) const {
  return acceleration(t, massInverse(t), force);
}

DriveVector ArchiDynamics::driveAccelerationBias(const Pose& pose, const Pose& velocity) const {
  MotionTerms t;
  motionTerms(pose, velocity, t);
  return t.bias;
}

DriveVector ArchiDynamics::driveAccelerationBias(const Pose& pose, const Pose& velocity,
                                                 double cos_theta, double sin_theta) const {
  MotionTerms t;
  motionTerms(pose, velocity, cos_theta, sin_theta, t);
  return t.bias;
}

DriveVector ArchiDynamics::driveAcceleration(const Pose& pose, const Pose& velocity,
                                             const Pose& acceleration) const {
  return kinematics_.jacobian(pose) * acceleration + driveAccelerationBias(pose, velocity);
}

Pose ArchiDynamics::forwardDynamics(const Pose& pose, const Pose& velocity,
                                    const DriveVector& force) const {
  MotionTerms t;
  motionTerms(pose, velocity, t);
  return acceleration(t, force);
}

Wrench ArchiDynamics::inverseDynamics(const Pose& pose, const Pose& velocity,
                                      const Pose& acceleration) const {
  return inverseDynamics(kinematics_.jacobian(pose), pose, velocity, acceleration);
}

Wrench ArchiDynamics::inverseDynamics(const DriveJacobian& jm, const Pose& pose,
                                      const Pose& velocity, const Pose& acceleration) const {
  return inverseDynamics(jm, pose, velocity, acceleration, std::cos(pose.z()), std::sin(pose.z()));
}

Wrench ArchiDynamics::inverseDynamics(const DriveJacobian& jm, const Pose& pose,
                                      const Pose& velocity, const Pose& acceleration, double c,
                                      double s) const {
  return taskMass(jm) * acceleration +
         jm.transpose() * (drive_mass_ * driveAccelerationBias(pose, velocity, c, s));
}

double ArchiDynamics::kineticEnergy(const Pose& pose, const Pose& velocity) const {
  return 0.5 * velocity.dot(taskMass(kinematics_.jacobian(pose)) * velocity);
}

}  // namespace nacelle::archi
