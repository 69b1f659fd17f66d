// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/five_bar_regressor.hpp"

#include <cmath>

#include <Eigen/LU>

#include "robots/friction.hpp"

namespace nacelle::identification {

bool fiveBarRegressorRows(const five_bar::FiveBarKinematics& kinematics, const five_bar::Point& c,
                          const five_bar::Joints& q, const five_bar::Joints& q_dot,
                          const five_bar::Joints& q_ddot, double coulomb_width, double min_delta,
                          FiveBarRegressorRows& w) {
  const five_bar::Elbows e = kinematics.elbows(q);
  if (!(std::abs(kinematics.delta(c, e)) >= min_delta)) return false;
  const five_bar::Jacobians j = kinematics.jacobians(c, q, e);
  if (!(std::abs(j.b.determinant()) > 0.0)) return false;
  const Eigen::Matrix2d a_inv = j.a.inverse();
  const five_bar::Point x_dot = -a_inv * j.b * q_dot;
  const five_bar::Point x_ddot =
      -a_inv * (j.b * q_ddot + kinematics.velocityProduct(c, e, x_dot, q_dot));
  w.setZero();
  for (int i = 0; i < 2; ++i) {
    w(i, kMotorInertia + i) = q_ddot[i];
    w(i, kMotorCoulomb + i) = friction::smoothSign(q_dot[i], coulomb_width);
    w(i, kMotorViscous + i) = q_dot[i];
  }
  w.col(kPlatformMass) = -j.b.transpose() * (a_inv.transpose() * x_ddot);
  return w.allFinite();
}

bool fiveBarJointMotion(const five_bar::FiveBarKinematics& kinematics, const five_bar::Point& x,
                        const five_bar::Point& x_dot, const five_bar::Point& x_ddot,
                        five_bar::Joints& q, five_bar::Joints& q_dot, five_bar::Joints& q_ddot) {
  if (!kinematics.inverse(x, q)) return false;
  const five_bar::Elbows e = kinematics.elbows(q);
  const five_bar::Jacobians j = kinematics.jacobians(x, q, e);
  q_dot = j.j_inv * x_dot;
  q_ddot = -j.b.inverse() * (j.a * x_ddot + kinematics.velocityProduct(x, e, x_dot, q_dot));
  return q_dot.allFinite() && q_ddot.allFinite();
}

}  // namespace nacelle::identification
