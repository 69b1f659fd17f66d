// SPDX-License-Identifier: GPL-3.0-or-later
#include "robots/archi/archi_forward_kinematics.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "robots/archi/normal_matrix.hpp"
#include "units/nearby_angle.hpp"

namespace nacelle::archi {
namespace {

/// θ + 2πk closest to `near`.
double unwrapNear(double theta, double near) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return theta + kTwoPi * std::round((near - theta) / kTwoPi);
}

double poseDistance(const Pose& a, const Pose& b) {
  const double dtheta = unwrapNear(a.z(), b.z()) - b.z();
  return std::hypot(a.x() - b.x(), a.y() - b.y()) + std::abs(dtheta);
}

}  // namespace

int ArchiForwardKinematics::subsetCandidates(const DriveVector& q, int omitted,
                                             std::array<Pose, 2>& poses) const {
  const ArchiModel& m = kinematics_.model();
  const double l = m.arm_length;
  const double d = m.nacelle_half_width;
  if (omitted < 0 || omitted >= kDriveCount || !q.allFinite()) return 0;

  // Any three of four drives hold one complete pair; it fixes its joint point exactly.
  const bool pair12_complete = omitted >= 2;
  const int a = pair12_complete ? 0 : 2;  // first drive of the complete pair
  const double half_span = 0.5 * (q[a + 1] - q[a]);
  if (!(half_span > 0.0) || half_span >= l) return 0;
  const Eigen::Vector2d known(0.5 * (q[a] + q[a + 1]),
                              m.working_side * std::sqrt(l * l - half_span * half_span));

  // The other joint point is 2d from the known one and L from the lone drive's carriage.
  const int lone = omitted ^ 1;  // partner of the omitted drive in its pair
  const Eigen::Vector2d carriage(q[lone], 0.0);
  const Eigen::Vector2d delta = carriage - known;
  const double dist = delta.norm();
  const double r0 = 2.0 * d;
  if (dist > r0 + l || dist < std::abs(l - r0) || dist == 0.0) return 0;
  const double along = (r0 * r0 - l * l + dist * dist) / (2.0 * dist);
  const double h = std::sqrt(std::max(0.0, r0 * r0 - along * along));
  const Eigen::Vector2d base = known + along * delta / dist;
  const Eigen::Vector2d perp(-delta.y() / dist, delta.x() / dist);

  int count = 0;
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector2d other = base + sign * h * perp;
    // Keep the working side, and the carriage on its own side of the joint point: the first
    // drive of a pair sits at x_B − s, the second at x_B + s.
    if (other.y() * m.working_side <= 0.0) continue;
    const bool lone_is_first = (lone % 2) == 0;
    if (lone_is_first ? other.x() <= q[lone] : other.x() >= q[lone]) continue;
    const Eigen::Vector2d b12 = pair12_complete ? known : other;
    const Eigen::Vector2d b34 = pair12_complete ? other : known;
    const Eigen::Vector2d c = 0.5 * (b12 + b34);
    const Pose pose(c.x(), c.y(), std::atan2(b34.y() - b12.y(), b34.x() - b12.x()));
    if (count == 1 && poseDistance(pose, poses[0]) < 1e-12) break;  // tangent circles
    poses[count++] = pose;
    if (h == 0.0) break;
  }
  return count;
}

ForwardSolution ArchiForwardKinematics::subset(const DriveVector& q, int omitted,
                                               const Pose& reference) const {
  ForwardSolution out;
  std::array<Pose, 2> candidates;
  const int count = subsetCandidates(q, omitted, candidates);
  if (count == 0) return out;
  int best = 0;
  if (count == 2 && poseDistance(candidates[1], reference) < poseDistance(candidates[0], reference))
    best = 1;
  out.pose = candidates[best];
  out.pose.z() = unwrapNear(out.pose.z(), reference.z());
  out.status = ForwardStatus::kConverged;
  DriveVector predicted;
  kinematics_.inverse(out.pose, predicted);
  double sq = 0.0;
  for (int i = 0; i < kDriveCount; ++i)
    if (i != omitted) sq += (q[i] - predicted[i]) * (q[i] - predicted[i]);
  out.residual = std::sqrt(sq);
  return out;
}

ForwardSolution ArchiForwardKinematics::leastSquares(const DriveVector& q,
                                                     const std::optional<Pose>& guess) const {
  ForwardSolution out;
  if (!q.allFinite()) return out;
  Pose x;
  if (guess) {
    x = *guess;
  } else {
    // Start from the three-drive pose that best predicts the drive it left out.
    std::array<Pose, 2> candidates;
    const int count = subsetCandidates(q, 3, candidates);
    if (count == 0) return out;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      DriveVector predicted;
      kinematics_.inverse(candidates[i], predicted);
      const double miss = std::abs(predicted[3] - q[3]);
      if (miss < best) {
        best = miss;
        x = candidates[i];
      }
    }
  }

  return iterate(q, x, nullptr);
}

ForwardSolution ArchiForwardKinematics::leastSquares(const DriveVector& q, const Pose& guess,
                                                     WarmStart& warm) const {
  if (!q.allFinite()) return ForwardSolution{};
  return iterate(q, guess, &warm);
}

ForwardSolution ArchiForwardKinematics::iterate(const DriveVector& q, Pose x,
                                                WarmStart* warm) const {
  ForwardSolution out;
  DriveVector predicted;
  DriveJacobian jm;
  double c, s;  // of x
  // Bit for bit the last iterate (memcmp: −0 is not +0 to sin): its kinematics are known.
  int trig_steps = 0;  // series steps behind c and s
  if (warm && warm->valid && warm->trig_steps < kTrigRefresh &&
      std::memcmp(warm->pose.data(), x.data(), sizeof(double) * 3) == 0) {
    predicted = warm->predicted;
    jm = warm->jm;
    c = warm->cos_theta;
    s = warm->sin_theta;
    trig_steps = warm->trig_steps;
  } else {
    c = std::cos(x.z());
    s = std::sin(x.z());
    if (!kinematics_.inverse(x, c, s, predicted, jm)) {
      if (warm) warm->valid = false;
      return out;
    }
  }
  double residual = (q - predicted).norm();
  out.status = ForwardStatus::kNotConverged;
  for (int it = 1; it <= options_.max_iterations; ++it) {
    out.iterations = it;
    Pose step = NormalMatrix(jm).solve(jm.transpose() * (q - predicted));
    // A step this small says x is the solution to within it: stop at x, whose drive positions
    // and J_m are known, rather than pay the inverse kinematics of a point 10 pm away.
    const double step_size = step.norm();
    if (step_size < options_.step_tolerance) {
      out.status = ForwardStatus::kConverged;
      break;
    }
    // Halve a step that leaves the reachable set or does not reduce the residual.
    Pose next;
    DriveVector next_predicted;
    DriveJacobian next_jm;
    double next_c = 1.0, next_s = 0.0;
    double next_residual = std::numeric_limits<double>::infinity();
    bool full_step = true;
    for (int halving = 0; halving < 30; ++halving) {
      next = x + step;
      const units::CosSin trig = units::cosSinAfterStep(x.z(), c, s, step.z());
      next_c = trig.cos;
      next_s = trig.sin;
      if (kinematics_.inverse(next, next_c, next_s, next_predicted, next_jm)) {
        next_residual = (q - next_predicted).norm();
        if (next_residual <= residual * (1.0 + 1e-12) + 1e-15) break;
      }
      step *= 0.5;
      full_step = false;
    }
    if (!std::isfinite(next_residual)) break;
    x = next;
    predicted = next_predicted;
    jm = next_jm;
    c = next_c;
    s = next_s;
    residual = next_residual;
    ++trig_steps;
    if (full_step && step_size < options_.final_step) {
      out.status = ForwardStatus::kConverged;
      break;
    }
  }
  out.pose = x;
  out.residual = residual;
  if (warm) *warm = WarmStart{x, predicted, jm, c, s, trig_steps, true};
  return out;
}

}  // namespace nacelle::archi
