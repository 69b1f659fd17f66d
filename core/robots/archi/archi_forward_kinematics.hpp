// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Forward kinematics of ARCHI from measured drive positions (paper section II.2.1).
//
// With four drives and three degrees of freedom the measurements over-determine the pose. On a
// perfect robot any three drives give the same pose; on a real one (arm length errors, drive
// offsets) they do not, so the estimate the controller uses is the least-squares pose over all
// four, and its residual says how inconsistent the four measurements are.

#include <array>
#include <optional>

#include "robots/archi/archi_kinematics.hpp"

namespace nacelle::archi {

enum class ForwardStatus {
  kConverged,     ///< the pose explains the measurements (to the residual reported)
  kNoSolution,    ///< no pose reaches these drive positions (a pair too far apart, ...)
  kNotConverged,  ///< the iteration limit was hit; pose is the last iterate
};

struct ForwardSolution {
  ForwardStatus status = ForwardStatus::kNoSolution;
  Pose pose = Pose::Zero();
  int iterations = 0;
  /// ‖q_measured − IK(pose)‖ (m): zero for consistent measurements, grows with their
  /// inconsistency. For a subset solution, over the three drives used.
  double residual = 0.0;
};

struct ForwardOptions {
  int max_iterations = 20;
  /// Stop at the iterate whose Gauss–Newton step is below this (m, rad): 10 pm, far below any
  /// sensor.
  double step_tolerance = 1e-11;
  /// Stop after a full Gauss–Newton step below this (m, rad), without computing the step
  /// that would confirm it. Near the solution Gauss–Newton converges quadratically: along the
  /// paper's move the step after one of δ measures 0.5 δ² to 15 δ², so after a step below
  /// 1 µm the error left is below about 1e-11, the step tolerance's class.
  double final_step = 1e-6;
};

class ArchiForwardKinematics {
 public:
  explicit ArchiForwardKinematics(const ArchiModel& model, ForwardOptions options = {})
      : kinematics_(model), options_(options) {}

  /// Least squares over all four drives by Gauss–Newton, from `guess` (the previous estimate
  /// in a control loop: converges in one or two steps). Without a guess it starts from the
  /// three-drive solution that best predicts the fourth drive.
  ForwardSolution leastSquares(const DriveVector& q, const std::optional<Pose>& guess) const;

  /// The last iterate of a solve and its drive positions and J_m: a control loop's next guess
  /// is that iterate, so its inverse kinematics need not be computed again.
  static constexpr int kTrigRefresh = 64;
  struct WarmStart {
    Pose pose = Pose::Zero();
    DriveVector predicted = DriveVector::Zero();
    DriveJacobian jm = DriveJacobian::Zero();
    /// cos θ and sin θ of pose: the controller's Jacobians at the estimate need them again.
    double cos_theta = 1.0, sin_theta = 0.0;
    /// Series steps since cos_theta and sin_theta came from libm: past kTrigRefresh the next
    /// solve takes libm's again, so the steps' few-ulp errors cannot add up cycle after cycle.
    int trig_steps = 0;
    bool valid = false;
  };
  /// leastSquares(q, guess), reusing `warm` when it holds `guess` exactly and leaving the last
  /// iterate in it: the same numbers, one inverse kinematics fewer. RT-safe.
  ForwardSolution leastSquares(const DriveVector& q, const Pose& guess, WarmStart& warm) const;

  /// The exact pose from three drives, leaving out drive `omitted` (0–3). Two poses may fit;
  /// the one nearest `reference` is returned, θ unwrapped to within π of reference θ.
  ForwardSolution subset(const DriveVector& q, int omitted, const Pose& reference) const;

  /// Both poses (0, 1 or 2) that fit the three drives other than `omitted`, θ in (−π, π].
  int subsetCandidates(const DriveVector& q, int omitted, std::array<Pose, 2>& poses) const;

 private:
  /// Gauss–Newton from x (q finite).
  ForwardSolution iterate(const DriveVector& q, Pose x, WarmStart* warm) const;

  ArchiKinematics kinematics_;
  ForwardOptions options_;
};

}  // namespace nacelle::archi
