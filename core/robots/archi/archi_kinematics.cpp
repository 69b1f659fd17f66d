// SPDX-License-Identifier: GPL-3.0-or-later
#include "robots/archi/archi_kinematics.hpp"

#include <cassert>
#include <cmath>

#include <Eigen/Cholesky>

namespace nacelle::archi {

JointPoints ArchiKinematics::jointPoints(const Pose& pose) const {
  const Eigen::Vector2d c(pose.x(), pose.y());
  const Eigen::Vector2d u(std::cos(pose.z()), std::sin(pose.z()));
  const double d = model_.nacelle_half_width;
  return {c - d * u, c + d * u};
}

bool ArchiKinematics::inverse(const Pose& pose, DriveVector& q) const {
  const JointPoints b = jointPoints(pose);
  const double l2 = model_.arm_length * model_.arm_length;
  const double r1 = l2 - b.b12.y() * b.b12.y();
  const double r2 = l2 - b.b34.y() * b.b34.y();
  if (!(r1 > 0.0) || !(r2 > 0.0)) return false;  // also refuses NaN
  const double s1 = std::sqrt(r1);
  const double s2 = std::sqrt(r2);
  q << b.b12.x() - s1, b.b12.x() + s1, b.b34.x() - s2, b.b34.x() + s2;
  return true;
}

bool ArchiKinematics::inverse(const Pose& pose, DriveVector& q, DriveJacobian& jm) const {
  return inverse(pose, std::cos(pose.z()), std::sin(pose.z()), q, jm);
}

bool ArchiKinematics::inverse(const Pose& pose, double c, double s, DriveVector& q,
                              DriveJacobian& jm) const {
  // Both pairs at once, one in each lane of a packet: the forward kinematics call this at
  // every Gauss–Newton step, and paired its roots and divisions are one instruction each.
  using Pair = Eigen::Array2d;  // (B12, B34)
  const double l2 = model_.arm_length * model_.arm_length;
  const double d = model_.nacelle_half_width;
  const Pair sd(d, -d);
  const Pair yb = pose.y() - sd * s;
  const Pair r = l2 - yb * yb;
  if (!(r(0) > 0.0) || !(r(1) > 0.0)) return false;
  const Pair root = r.sqrt();
  const Pair xb = pose.x() - sd * c;
  const Pair first = xb - root, second = xb + root;
  q << first(0), second(0), first(1), second(1);
  // yb/√r as yb·√r·(1/r): the division runs beside the root instead of after it.
  const Pair t = yb * root * r.inverse();
  const Pair turn_first = sd * (s - t * c), turn_second = sd * (s + t * c);
  jm.col(0).setOnes();
  jm.col(1) << t(0), -t(0), t(1), -t(1);
  jm.col(2) << turn_first(0), turn_second(0), turn_first(1), turn_second(1);
  return true;
}

JacobianParts ArchiKinematics::jacobianParts(const Pose& pose) const {
  return jacobianParts(pose, std::cos(pose.z()), std::sin(pose.z()));
}

JacobianParts ArchiKinematics::jacobianParts(const Pose& pose, double c, double s) const {
  const double l2 = model_.arm_length * model_.arm_length;
  const double d = model_.nacelle_half_width;
  // The joint points' heights, B12 = C − d u and B34 = C + d u.
  const double y12 = pose.y() - d * s;
  const double y34 = pose.y() + d * s;
  assert(l2 > y12 * y12 && l2 > y34 * y34 && "jacobian of an unreachable pose");
  const double t1 = y12 / std::sqrt(l2 - y12 * y12);
  const double t2 = y34 / std::sqrt(l2 - y34 * y34);
  DriveJacobian jm;
  jm << 1, t1, d * (s - t1 * c),  //
      1, -t1, d * (s + t1 * c),   //
      1, t2, d * (-s + t2 * c),   //
      1, -t2, d * (-s - t2 * c);
  return jacobianParts(jm, c, s);
}

JacobianParts ArchiKinematics::jacobianParts(const DriveJacobian& jm, double c, double s) const {
  const double d = model_.nacelle_half_width;
  JacobianParts p;
  // B12 = C − d u, B34 = C + d u, u̇ = θ̇ (−sin θ, cos θ).
  p.g << 1, 0, d * s,  //
      0, 1, -d * c,    //
      1, 0, -d * s,    //
      0, 1, d * c;
  // A pair's drives move with its joint point as (1, ±t), t = y_B/s: J_m's y column.
  p.pair12 << 1, jm(0, 1), 1, jm(1, 1);
  p.pair34 << 1, jm(2, 1), 1, jm(3, 1);
  // Rows 1–3: W = Gᵀ (f1, f2); row 4: the compression (f1 − f2)·u.
  p.jf.topRows<3>() = p.g.transpose();
  p.jf.row(3) << c, s, -c, -s;
  p.jm = jm;
  return p;
}

VelocityEquation ArchiKinematics::velocityEquation(const Pose& pose) const {
  const JointPoints b = jointPoints(pose);
  const double l2 = model_.arm_length * model_.arm_length;
  const double y12 = b.b12.y();
  const double y34 = b.b34.y();
  const double s1 = std::sqrt(l2 - y12 * y12);
  const double s2 = std::sqrt(l2 - y34 * y34);
  VelocityEquation e;
  // Constraint of drive i: (x_B − q_i)² + y_B² = L², with x_B − q_i = ±s. Its time derivative
  // (x_B − q_i) q̇_i = (x_B − q_i) ẋ_B + y_B ẏ_B gives J_q q̇ = J_v v.
  e.jq.setZero();
  e.jq.diagonal() << s1, -s1, s2, -s2;
  e.jv << s1, y12, 0, 0,  //
      -s1, y12, 0, 0,     //
      0, 0, s2, y34,      //
      0, 0, -s2, y34;
  return e;
}

DriveJacobian ArchiKinematics::jacobian(const Pose& pose) const {
  const JointPoints b = jointPoints(pose);
  const double l2 = model_.arm_length * model_.arm_length;
  const double t1 = b.b12.y() / std::sqrt(l2 - b.b12.y() * b.b12.y());
  const double t2 = b.b34.y() / std::sqrt(l2 - b.b34.y() * b.b34.y());
  const double d = model_.nacelle_half_width;
  const double c = std::cos(pose.z());
  const double s = std::sin(pose.z());
  DriveJacobian jm;
  // The paper's J_m, eq. (1), written out.
  jm << 1, t1, d * (s - t1 * c),  //
      1, -t1, d * (s + t1 * c),   //
      1, t2, d * (-s + t2 * c),   //
      1, -t2, d * (-s - t2 * c);
  return jm;
}

Pose ArchiKinematics::nacelleVelocity(const DriveJacobian& jm, const DriveVector& drive_velocity) {
  return NormalMatrix(jm).solve(jm.transpose() * drive_velocity);
}

Pose ArchiKinematics::nacelleVelocity(const NormalMatrix& normal, const DriveJacobian& jm,
                                      const DriveVector& drive_velocity) {
  return normal.solve(jm.transpose() * drive_velocity);
}

}  // namespace nacelle::archi
