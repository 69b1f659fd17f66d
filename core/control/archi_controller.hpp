// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The ARCHI controller, one step per control cycle (2 kHz): estimate the nacelle state from the
// drive measurements, Cartesian PD with computed-torque feed-forward → nacelle wrench W, then
// every force-distribution strategy on that same W; the selected one (or a blend while
// switching) is applied.
//
// RT-safe: step() allocates nothing and never throws. The model is the controller's own
// (nominal, identified) one; it never sees the plant's.

#include <array>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "robots/archi/archi_dynamics.hpp"
#include "robots/archi/archi_forward_kinematics.hpp"
#include "trajectory/setpoint.hpp"

namespace nacelle::control {

using archi::DriveVector;
using archi::Pose;
using distribution::Strategy;

struct ArchiControlSettings {
  double rate = 2000.0;             ///< Hz
  double natural_frequency = 25.0;  ///< Hz, of the Cartesian error dynamics
  double damping_ratio = 1.0;
  double strategy_blend = 0.05;  ///< s, default blend when switching strategy
  double preload = 0.0;          ///< N, two-arm compression preload
};

struct ControlOutput {
  archi::ForwardSolution estimate;  ///< x from the measured q (least squares)
  Pose velocity = Pose::Zero();     ///< ẋ = J_m⁺ q̇
  Pose error = Pose::Zero();        ///< x_d − x (m, m, rad)
  Pose velocity_error = Pose::Zero();
  archi::Wrench wrench = archi::Wrench::Zero();  ///< W the drives must produce (N, N, N·m)
  /// Every strategy's solution for W, indexed by Strategy (with applied strategies only, the
  /// ones not applied this cycle are zero).
  std::array<distribution::DistributionResult, distribution::kStrategyCount> strategies{};
  DriveVector applied = DriveVector::Zero();         ///< the force commands sent (N)
  DriveVector null_direction = DriveVector::Zero();  ///< unit, + compresses the nacelle
  double applied_lambda = 0.0;                       ///< null coordinate of the applied forces (N)
  Strategy selected = Strategy::kMinEuclideanNorm;
  double blend = 1.0;  ///< 0 → all previous strategy, 1 → all selected
  bool valid = false;  ///< false: the estimate failed; applied is zero
};

class ArchiController {
 public:
  ArchiController(const archi::ArchiModel& nominal, const ArchiControlSettings& settings);

  /// Take the measured q as the starting estimate (forward kinematics without a guess).
  /// Returns false when no pose explains q.
  bool reset(const DriveVector& measured_position);

  /// One control cycle. RT thread.
  const ControlOutput& step(const DriveVector& measured_position,
                            const DriveVector& measured_velocity,
                            const trajectory::CartesianSetpoint& setpoint);

  /// Switch strategy, blending the forces over `blend_time` s (0: at once). RT-safe.
  void selectStrategy(Strategy strategy, double blend_time);
  void setPreload(double preload) { two_arm_.setPreload(preload); }
  /// Compute only the strategies whose forces are applied (the selected one, and the previous
  /// one while blending) instead of all three for the live comparison: what an experiment of
  /// one strategy needs, about half the cost of a step. The applied forces are the same
  /// either way. RT-safe.
  void setAppliedStrategiesOnly(bool only) { applied_only_ = only; }
  /// Gains as natural frequency (Hz) and damping ratio.
  void setGains(double natural_frequency, double damping_ratio);

  Strategy selected() const { return selected_; }
  const ControlOutput& output() const { return out_; }
  const Pose& estimate() const { return estimate_; }
  const archi::ArchiDynamics& dynamics() const { return dynamics_; }

 private:
  archi::ArchiModel model_;
  archi::ArchiDynamics dynamics_;
  archi::ArchiForwardKinematics forward_;
  ArchiControlSettings settings_;
  double kp_ = 0.0, kd_ = 0.0;

  distribution::TwoArmLike two_arm_;
  distribution::MinEuclideanNorm min2_;
  distribution::MinInfinityNorm min_inf_;
  std::array<const distribution::ForceDistribution*, distribution::kStrategyCount> strategies_;

  Strategy selected_ = Strategy::kMinEuclideanNorm;
  Strategy previous_ = Strategy::kMinEuclideanNorm;
  double blend_elapsed_ = 0.0, blend_time_ = 0.0;
  bool applied_only_ = false;

  Pose estimate_ = Pose::Zero();
  archi::ArchiForwardKinematics::WarmStart warm_;  // the last estimate's kinematics
  ControlOutput out_;
};

}  // namespace nacelle::control
