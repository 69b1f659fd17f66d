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
}

Eigen::Matrix3d ArchiDynamics::taskMass(const DriveJacobian& jm) const {
  return nacelle_mass_ + drive_mass_ * jm.transpose() * jm;
}

bool ArchiDynamics::motionTerms(const Pose& pose, const Pose& velocity, MotionTerms& t) const {
  // Per pair (B12 = C − d u: sign +1; B34 = C + d u: sign −1), with s = sqrt(L² − y_B²),
  // t = y_B/s: q = x_B ∓ s, and J_m's rows are (1, ±t, ±d sin θ ∓ t d cos θ) (paper eq. 1).
  // Differentiating q twice, the terms without ẍ:
  //   x_B'' ⊃ sign·d cos θ θ̇²,  y_B'' ⊃ sign·d sin θ θ̇²,
  //   s'' ⊃ −ẏ_B² L²/s³ − y_B (y_B'' bias)/s.
  const double l = kinematics_.model().arm_length;
  const double d = kinematics_.model().nacelle_half_width;
  const double c = std::cos(pose.z());
  const double s = std::sin(pose.z());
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
    const double slope = yb[pair] / root[pair];
    const int first = 2 * pair, second = 2 * pair + 1;
    t.q[first] = xb - root[pair];
    t.q[second] = xb + root[pair];
    t.jm.row(first) << 1.0, slope, sign * d * (s - slope * c);
    t.jm.row(second) << 1.0, -slope, sign * d * (s + slope * c);
    const double yb_dot = velocity.y() - sign * d * c * w;
    const double xb_bias = sign * d * c * w * w;
    const double yb_bias = sign * d * s * w * w;
    const double r = root[pair];
    const double s_bias = -yb_dot * yb_dot * l * l / (r * r * r) - yb[pair] * yb_bias / r;
    t.bias[first] = xb_bias - s_bias;
    t.bias[second] = xb_bias + s_bias;
  }
  t.drive_velocity = t.jm * velocity;
  return true;
}

Pose ArchiDynamics::acceleration(const MotionTerms& t, const DriveVector& force) const {
  return acceleration(t, massInverse(t), force);
}

Eigen::Matrix3d ArchiDynamics::massInverse(const MotionTerms& t) const {
  // M is symmetric positive definite and 3×3: the closed-form inverse is exact enough and
  // several times cheaper than a factorisation.
  return taskMass(t.jm).inverse();
}

Pose ArchiDynamics::acceleration(const MotionTerms& t, const Eigen::Matrix3d& mass_inverse,
                                 const DriveVector& force) const {
  return mass_inverse * (t.jm.transpose() * (force - drive_mass_ * t.bias));
}

DriveVector ArchiDynamics::driveAccelerationBias(const Pose& pose, const Pose& velocity) const {
  MotionTerms t;
  motionTerms(pose, velocity, t);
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
  return taskMass(jm) * acceleration +
         jm.transpose() * (drive_mass_ * driveAccelerationBias(pose, velocity));
}

double ArchiDynamics::kineticEnergy(const Pose& pose, const Pose& velocity) const {
  return 0.5 * velocity.dot(taskMass(kinematics_.jacobian(pose)) * velocity);
}

}  // namespace nacelle::archi
