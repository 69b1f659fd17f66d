// SPDX-License-Identifier: GPL-3.0-or-later
#include "robots/five_bar/five_bar_kinematics.hpp"

#include <cmath>

#include <Eigen/LU>

namespace nacelle::five_bar {
namespace {

double cross(const Point& u, const Point& v) {
  return u.x() * v.y() - u.y() * v.x();
}

}  // namespace

bool FiveBarKinematics::inverse(const Point& c, Joints& q) const {
  const double l = model_.link_length;
  const Point motors[2] = {motorA(), motorE()};
  Joints out;
  for (int leg = 0; leg < 2; ++leg) {
    // The elbow is on the circles of radius l around the motor and around C.
    const Point m = motors[leg];
    const Point to_c = c - m;
    const double dist = to_c.norm();
    if (!(dist > 0.0) || dist > 2.0 * l || !c.allFinite()) return false;
    const double h = std::sqrt(std::max(0.0, l * l - 0.25 * dist * dist));
    const Point mid = m + 0.5 * to_c;
    const Point perp(-to_c.y() / dist, to_c.x() / dist);
    // Working mode: the elbow on the side of the line motor → C that the mode says.
    const Point elbow = mid + model_.working_mode[leg] * h * perp;
    out[leg] = std::atan2(elbow.y() - m.y(), elbow.x() - m.x());
  }
  q = out;
  return true;
}

bool FiveBarKinematics::forward(const Joints& q, int mode, Point& c) const {
  return forward(q, elbows(q), mode, c);
}

bool FiveBarKinematics::forward(const Joints& q, const Elbows& e, int mode, Point& c) const {
  const double l = model_.link_length;
  const Point bd = e.d - e.b;
  const double dist = bd.norm();
  if (!(dist > 0.0) || dist > 2.0 * l || !q.allFinite()) return false;
  const double h = std::sqrt(std::max(0.0, l * l - 0.25 * dist * dist));
  const Point mid = e.b + 0.5 * bd;
  const Point perp(-bd.y() / dist, bd.x() / dist);
  // δ = sin∠(CB, CD) = cross(B − C, D − C)/l²; with C = mid + s·h·perp it has the sign of s.
  c = mid + (mode >= 0 ? 1.0 : -1.0) * h * perp;
  return true;
}

bool FiveBarKinematics::forwardNearest(const Joints& q, const Point& reference, Point& c, int& mode,
                                       double stretch_tolerance) const {
  return forwardNearest(q, elbows(q), reference, c, mode, stretch_tolerance);
}

bool FiveBarKinematics::forwardNearest(const Joints& q, const Elbows& e, const Point& reference,
                                       Point& c, int& mode, double stretch_tolerance) const {
  const double dist = (e.d - e.b).norm(), l = model_.link_length;
  if (q.allFinite() && dist > 2.0 * l && dist <= 2.0 * l * (1.0 + stretch_tolerance)) {
    c = 0.5 * (e.b + e.d);
    const Point bd = e.d - e.b;
    mode = cross(bd, reference - e.b) >= 0.0 ? 1 : -1;
    return true;
  }
  Point up, down;
  if (!forward(q, e, 1, up) || !forward(q, e, -1, down)) return false;
  const bool take_up = (up - reference).squaredNorm() <= (down - reference).squaredNorm();
  c = take_up ? up : down;
  mode = take_up ? 1 : -1;
  return true;
}

Eigen::Vector2d FiveBarKinematics::velocityProduct(const Point& c, const Joints& q,
                                                   const Point& c_dot, const Joints& q_dot) const {
  return velocityProduct(c, elbows(q), c_dot, q_dot);
}

Eigen::Vector2d FiveBarKinematics::velocityProduct(const Point& c, const Elbows& e,
                                                   const Point& c_dot, const Joints& q_dot) const {
  // h_i = |C − E_i|² − l² with E_i the elbow of motor M_i, so ḧ_i = A_i ẍ + B_ii q̈_i
  // + 2|Ċ − Ė_i|² + 2 (C − E_i)·(E_i − M_i) q̇_i², from Ë_i = ∂E_i/∂q_i q̈_i − (E_i − M_i) q̇_i².
  const Point motors[2] = {motorA(), motorE()};
  const Point elbow[2] = {e.b, e.d};
  Eigen::Vector2d product;
  for (int i = 0; i < 2; ++i) {
    const Point radial = elbow[i] - motors[i];
    const Point elbow_velocity = q_dot[i] * Point(-radial.y(), radial.x());
    const Point relative = c_dot - elbow_velocity;
    product[i] =
        2.0 * relative.squaredNorm() + 2.0 * (c - elbow[i]).dot(radial) * q_dot[i] * q_dot[i];
  }
  return product;
}

Jacobians FiveBarKinematics::jacobians(const Point& c, const Joints& q) const {
  return jacobians(c, q, elbows(q));
}

Jacobians FiveBarKinematics::jacobians(const Point& c, const Joints& q, const Elbows& e) const {
  const double l = model_.link_length;
  Jacobians j;
  j.a.row(0) = 2.0 * (c - e.b).transpose();
  j.a.row(1) = 2.0 * (c - e.d).transpose();
  const Point db1 = l * Point(-std::sin(q[0]), std::cos(q[0]));
  const Point dd2 = l * Point(-std::sin(q[1]), std::cos(q[1]));
  j.b.setZero();
  j.b(0, 0) = -2.0 * (c - e.b).dot(db1);
  j.b(1, 1) = -2.0 * (c - e.d).dot(dd2);
  j.j_inv = -j.b.inverse() * j.a;
  return j;
}

double FiveBarKinematics::delta(const Point& c, const Joints& q) const {
  return delta(c, elbows(q));
}

double FiveBarKinematics::delta(const Point& c, const Elbows& e) const {
  const Point cb = e.b - c, cd = e.d - c;
  return cross(cb, cd) / (cb.norm() * cd.norm());
}

Point FiveBarKinematics::axisSingularPoint() const {
  const double l = model_.link_length, half = 0.5 * model_.base;
  return {0.0, std::sqrt(l * l - (l - half) * (l - half))};
}

double FiveBarKinematics::type1Measure(const Point& c, const Joints& q) const {
  const double l = model_.link_length;
  const Elbows e = elbows(q);
  const Point proximal[2] = {e.b - motorA(), e.d - motorE()};
  const Point distal[2] = {c - e.b, c - e.d};
  return std::min(std::abs(cross(proximal[0], distal[0])),
                  std::abs(cross(proximal[1], distal[1]))) /
         (l * l);
}

}  // namespace nacelle::five_bar
