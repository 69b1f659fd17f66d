// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated ARCHI the controller drives: rigid-body dynamics of the true robot, the drives'
// amplifiers (force loop of finite bandwidth, saturation, speed limiter), friction, end stops
// at the stroke ends, and position sensors with offsets, quantisation and noise.
//
// The plant is built from its own (true) model, which differs from the controller's by the
// mismatch setting; nothing here knows about the controller or the strategies.

#include <array>
#include <random>

#include "robots/archi/archi_dynamics.hpp"
#include "units/nearby_angle.hpp"

namespace nacelle::plant {

using archi::DriveVector;
using archi::Pose;

struct ArchiPlantSettings {
  int substeps = 4;                   ///< RK4 steps per control period
  double force_bandwidth = 800.0;     ///< Hz, first-order amplifier force loop
  double position_resolution = 1e-6;  ///< m per encoder count (0: none)
  double position_noise = 0.0;        ///< m rms, added before quantisation
  double mismatch = 0.03;  ///< fraction by which the true masses and friction exceed the model's
  /// Further factors on the true masses and inertias, and on the friction, beyond the
  /// mismatch: a study's model uncertainty draws them per cell, apart from each other.
  double mass_scale = 1.0;
  double inertia_scale = 1.0;  ///< on the nacelle's inertia alone, beyond mass_scale
  double friction_scale = 1.0;
  DriveVector drive_offsets = DriveVector::Zero();  ///< m, added to each sensor reading
  double end_stop_stiffness = 1e6;                  ///< N/m
  double end_stop_damping = 2e3;                    ///< N·s/m
  unsigned noise_seed = 1;
};

/// The true model: the controller's nominal one with masses, inertia and friction scaled up by
/// the mismatch fraction.
archi::ArchiModel trueModel(const archi::ArchiModel& nominal, double mismatch);

/// What the drives report each cycle.
struct DriveFeedback {
  DriveVector position;  ///< m, as the sensors read it (offset, noise, quantised)
  DriveVector velocity;  ///< m/s, difference of successive readings over the period
};

class ArchiPlant {
 public:
  ArchiPlant(const archi::ArchiModel& nominal, const ArchiPlantSettings& settings, double period);

  /// Place the robot at rest at `pose` (true pose), amplifiers at zero force. Returns false,
  /// leaving the plant unhealthy, if the pose is unreachable or a carriage outside its stroke.
  bool reset(const Pose& pose);

  /// Advance one control period with the drive force commands held (N, 4). Returns false if
  /// the state left the reachable set or became non-finite (the plant then stops changing).
  bool step(const DriveVector& force_command);

  DriveFeedback feedback() const { return feedback_; }

  // The truth, for experiments and tests only: a controller must use feedback().
  const Pose& truePose() const { return pose_; }
  const Pose& trueVelocity() const { return velocity_; }
  const Pose& trueAcceleration() const { return acceleration_; }
  const DriveVector& actualForce() const { return force_; }
  const DriveVector& trueDrivePositions() const { return terms_.q; }
  const DriveVector& trueDriveVelocities() const { return terms_.drive_velocity; }
  double kineticEnergy() const { return dynamics_.kineticEnergy(pose_, velocity_); }
  /// Work done on the robot by the amplifiers' forces since reset (J).
  double amplifierWork() const { return amplifier_work_; }
  /// Energy taken by friction and end stops since reset (J).
  double dissipated() const { return dissipated_; }
  double time() const { return time_; }
  const archi::ArchiModel& model() const { return model_; }
  bool healthy() const { return healthy_; }

 private:
  struct State {
    Pose pose, velocity;
    double amplifier_work, dissipated;
  };
  /// The mechanical state's rate under amplifier output `force`; `terms` and `mass_inverse`
  /// get the motion terms at s, whose θ has the cosine and sine `trig`.
  State derivative(const State& s, units::CosSin trig, const DriveVector& force, Pose& acceleration,
                   archi::MotionTerms& terms, archi::TaskMassInverse& mass_inverse) const;
  /// The same from the motion terms at s already computed.
  State rates(const State& s, const archi::MotionTerms& terms,
              const archi::TaskMassInverse& mass_inverse, const DriveVector& force,
              Pose& acceleration) const;
  /// Amplifier output k half-substeps into the period: the first-order force loop under a held
  /// command has an exact solution, so it is not integrated numerically.
  DriveVector forceAt(const DriveVector& start, const DriveVector& target, int half_steps) const {
    return target + (start - target) * decay_[static_cast<std::size_t>(half_steps)];
  }
  void measure();

  archi::ArchiModel model_;
  archi::ArchiDynamics dynamics_;
  ArchiPlantSettings settings_;
  double period_;
  double rate_;              // 1/period_
  double counts_per_metre_;  // 1/position_resolution
  double force_time_constant_;
  std::array<double, 201> decay_{};  // e^{−k h/2τ}, k half-substeps into the period
  // model_.drives' limits as vectors: four drives checked in one go at every RK4 stage.
  DriveVector stroke_min_, stroke_max_, max_speed_;

  Pose pose_ = Pose::Zero(), velocity_ = Pose::Zero(), acceleration_ = Pose::Zero();
  DriveVector force_ = DriveVector::Zero();
  double amplifier_work_ = 0.0, dissipated_ = 0.0, time_ = 0.0;
  bool healthy_ = true;

  units::CosSin trig_{};  // cos θ and sin θ of pose_
  static constexpr int kTrigRefresh = 64;
  int trig_steps_ = 0;          // steps since trig_ came from libm
  archi::MotionTerms terms_{};  // at the current state
  // The current state's inverse task mass: with terms_, the first RK4 stage of the next step
  // (at this state) needs no kinematics.
  archi::TaskMassInverse mass_inverse_{};
  bool terms_fresh_ = false;  // terms_ and mass_inverse_ are the current state's
  DriveFeedback feedback_;
  DriveVector previous_reading_ = DriveVector::Zero();
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace nacelle::plant
