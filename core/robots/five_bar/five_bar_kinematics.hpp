// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Kinematics of the five-bar (DexTAR paper, section 2; shared/DESIGN.md).
//
// B = A + l (cos q1, sin q1), D = E + l (cos q2, sin q2), end effector C = (x, y) with
// |C − B| = |C − D| = l. Loop closure h(x, q) = (|C − B|² − l², |C − D|² − l²) = 0, so
// A ẋ + B q̇ = 0 with A = ∂h/∂x, B = ∂h/∂q, and q̇ = J_inv ẋ, J_inv = −B⁻¹ A.
// Type 2 (parallel) singularity: det A = 0, CB and CD aligned; Type 1 (serial): det B = 0, a
// leg stretched or folded. δ = sin∠(CB, CD) measures the distance to Type 2; its sign is the
// assembly mode, which the robot changes by crossing a Type 2 singularity.

#include <cmath>

#include <Eigen/Core>

#include "robots/five_bar/five_bar_model.hpp"
#include "units/nearby_angle.hpp"

namespace nacelle::five_bar {

using Point = Eigen::Vector2d;   ///< end effector (x, y) in m
using Joints = Eigen::Vector2d;  ///< motor angles (q1, q2) in rad

struct Elbows {
  Point b, d;  ///< the elbows B and D (m)
};

struct Jacobians {
  Eigen::Matrix2d a;      ///< ∂h/∂x (m)
  Eigen::Matrix2d b;      ///< ∂h/∂q (m²/rad)
  Eigen::Matrix2d j_inv;  ///< q̇ = J_inv ẋ (rad/m), valid away from Type 1
};

class FiveBarKinematics {
 public:
  explicit FiveBarKinematics(const FiveBarModel& model) : model_(model) {}

  const FiveBarModel& model() const { return model_; }
  Point motorA() const { return {-0.5 * model_.base, 0.0}; }
  Point motorE() const { return {0.5 * model_.base, 0.0}; }

  /// Inline: the compliant plant calls it 40 times a control cycle.
  Elbows elbows(const Joints& q) const {
    return elbows({std::cos(q[0]), std::sin(q[0])}, {std::cos(q[1]), std::sin(q[1])});
  }
  /// The same from the cosine and sine of each motor angle.
  Elbows elbows(const units::CosSin& qa, const units::CosSin& qe) const {
    const double l = model_.link_length;
    return {motorA() + l * Point(qa.cos, qa.sin), motorE() + l * Point(qe.cos, qe.sin)};
  }

  /// Motor angles reaching C in the model's working mode; false if C is out of reach.
  bool inverse(const Point& c, Joints& q) const;

  /// C for joint angles q in assembly mode `mode` (±1, the sign of δ); false if the distal
  /// links cannot meet (|BD| > 2l).
  bool forward(const Joints& q, int mode, Point& c) const;
  /// The same with `e` = elbows(q) already computed (their trigonometry is most of the cost).
  bool forward(const Joints& q, const Elbows& e, int mode, Point& c) const;

  /// Both assembly modes' C, the one nearest `reference` chosen: how a controller tracks the
  /// assembly mode through a crossing (near the Type 2 singularity the two solutions merge, so
  /// the reference must be a prediction, not just the last estimate). `mode` gets its sign.
  /// A real loop stretches under tension, so its encoders can read elbows slightly more than
  /// two nominal links apart: up to `stretch_tolerance` (a fraction of 2l) C is then the
  /// singular point between them, the nearest pose the nominal model has.
  bool forwardNearest(const Joints& q, const Point& reference, Point& c, int& mode,
                      double stretch_tolerance = 0.0) const;
  /// The same with `e` = elbows(q) already computed.
  bool forwardNearest(const Joints& q, const Elbows& e, const Point& reference, Point& c, int& mode,
                      double stretch_tolerance = 0.0) const;

  Jacobians jacobians(const Point& c, const Joints& q) const;
  /// The same with the elbows of q already computed.
  Jacobians jacobians(const Point& c, const Joints& q, const Elbows& e) const;

  /// Ȧ ẋ + Ḃ q̇, the velocity-product part of ḧ: A ẍ + B q̈ + (Ȧ ẋ + Ḃ q̇) = 0.
  Eigen::Vector2d velocityProduct(const Point& c, const Joints& q, const Point& c_dot,
                                  const Joints& q_dot) const;
  /// The same with the elbows of q already computed.
  Eigen::Vector2d velocityProduct(const Point& c, const Elbows& e, const Point& c_dot,
                                  const Joints& q_dot) const;

  /// sin of the angle from CB to CD: 0 on the Type 2 singularity, its sign the assembly mode.
  double delta(const Point& c, const Joints& q) const;
  /// The same with the elbows of q already computed.
  double delta(const Point& c, const Elbows& e) const;

  /// The Type 2 singular point on the symmetry axis x = 0 with the distal links horizontal
  /// and the elbows outward: y = √(l² − (l − a/2)²) (0.08449 m for DexTAR; the paper rounds it
  /// to 0.084).
  Point axisSingularPoint() const;

  /// |det B| normalised to 1 for perpendicular links: 0 on a Type 1 singularity.
  double type1Measure(const Point& c, const Joints& q) const;

 private:
  FiveBarModel model_;
};

}  // namespace nacelle::five_bar
