// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated ARCHI the controller drives: rigid-body dynamics of the true robot, the drives'
// amplifiers (force loop of finite bandwidth, saturation, speed limiter), friction, end stops
// at the stroke ends, and position sensors with offsets, quantisation and noise.
//
// The plant is built from its own (true) model, which differs from the controller's by the
// mismatch setting; nothing here knows about the controller or the strategies.

#include <array>
#include <optional>
#include <random>

#include "robots/archi/archi_dynamics.hpp"
#include "units/nearby_angle.hpp"

namespace nacelle::plant {

using archi::DriveVector;
using archi::Pose;

/// The simulated robot's own value of each parameter identification measures, where the config
/// sets it (simulation.plant:); an unset one is the model's value times (1 + mismatch). A real
/// robot's drives differ from each other, so the drive parameters are per drive.
struct ArchiPlantValues {
  std::optional<double> nacelle_mass;           ///< kg
  std::optional<double> nacelle_inertia;        ///< kg·m² about C
  std::optional<double> arm_mass;               ///< kg, each arm
  std::optional<DriveVector> carriage_mass;     ///< kg
  std::optional<DriveVector> viscous_friction;  ///< N·s/m
  std::optional<DriveVector> coulomb_friction;  ///< N
  /// Force out per force commanded (1: as calibrated): an amplifier's or motor constant's error.
  std::optional<DriveVector> force_gain;
};

/// The plant's truth, every parameter resolved: what a test compares identified values with.
struct ArchiPlantTruth {
  double nacelle_mass = 0.0, nacelle_inertia = 0.0, arm_mass = 0.0;
  DriveVector carriage_mass = DriveVector::Zero();
  DriveVector viscous_friction = DriveVector::Zero();
  DriveVector coulomb_friction = DriveVector::Zero();
  DriveVector force_gain = DriveVector::Ones();
};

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
  ArchiPlantValues values;  ///< the truth set per parameter (the scales above still apply)
  DriveVector drive_offsets = DriveVector::Zero();  ///< m, added to each sensor reading
  double end_stop_stiffness = 1e6;                  ///< N/m
  double end_stop_damping = 2e3;                    ///< N·s/m
  unsigned noise_seed = 1;
};

/// The true model: the controller's nominal one with masses, inertia and friction scaled up by
/// the mismatch fraction.
archi::ArchiModel trueModel(const archi::ArchiModel& nominal, double mismatch);

/// The plant's parameters: `settings.values` where set, trueModel()'s otherwise, then the
/// study's scales.
ArchiPlantTruth plantTruth(const archi::ArchiModel& nominal, const ArchiPlantSettings& settings);

/// What the drives report each cycle.
struct DriveFeedback {
  DriveVector position;  ///< m, as the sensors read it (offset, noise, quantised)
  DriveVector velocity;  ///< m/s, difference of successive readings over the period
};

/// (M_x + J_mᵀ diag(m_q) J_m)⁻¹ with each drive's own moving mass m_q,i. Unequal masses couple
/// x with y and θ (Σ m_q,i J_m,i2 ≠ 0), so this is the full symmetric 3×3, where
/// archi::TaskMassInverse keeps only the block form equal masses give.
struct PerDriveMassInverse {
  double xx = 0.0, xy = 0.0, xt = 0.0, yy = 0.0, yt = 0.0, tt = 0.0;

  Pose operator*(const archi::Wrench& w) const {
    return {xx * w.x() + xy * w.y() + xt * w.z(), xy * w.x() + yy * w.y() + yt * w.z(),
            xt * w.x() + yt * w.y() + tt * w.z()};
  }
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
  /// ½ ẋᵀ M_x ẋ + ½ q̇ᵀ M_q q̇ with each drive's own mass (J).
  double kineticEnergy() const;
  /// Work done on the robot by the amplifiers' forces since reset (J).
  double amplifierWork() const { return amplifier_work_; }
  /// Energy taken by friction and end stops since reset (J).
  double dissipated() const { return dissipated_; }
  double time() const { return time_; }
  /// The true geometry and limits; its drive masses and frictions are the drives' means (the
  /// drives' own values are in truth()).
  const archi::ArchiModel& model() const { return model_; }
  const ArchiPlantTruth& truth() const { return truth_; }
  bool healthy() const { return healthy_; }

 private:
  struct State {
    Pose pose, velocity;
    double amplifier_work, dissipated;
  };
  /// The mechanical state's rate under amplifier output `force`; `terms` and `mass_inverse`
  /// get the motion terms at s, whose θ has the cosine and sine `trig`. MassInverse is
  /// archi::TaskMassInverse where the drives' masses are equal (ArchiDynamics's cheaper block
  /// form), PerDriveMassInverse where they differ.
  template <class MassInverse>
  State derivative(const State& s, units::CosSin trig, const DriveVector& force, Pose& acceleration,
                   archi::MotionTerms& terms, MassInverse& mass_inverse) const;
  /// The same from the motion terms at s already computed.
  template <class MassInverse>
  State rates(const State& s, const archi::MotionTerms& terms, const MassInverse& mass_inverse,
              const DriveVector& force, Pose& acceleration) const;
  template <class MassInverse>
  bool advance(const DriveVector& force_command, MassInverse& current_inverse);
  void invert(const archi::MotionTerms& terms, archi::TaskMassInverse& inverse) const {
    inverse = dynamics_.massInverse(terms);
  }
  void invert(const archi::MotionTerms& terms, PerDriveMassInverse& inverse) const;
  Pose accelerate(const archi::MotionTerms& terms, const archi::TaskMassInverse& inverse,
                  const DriveVector& force) const {
    return dynamics_.acceleration(terms, inverse, force);
  }
  Pose accelerate(const archi::MotionTerms& terms, const PerDriveMassInverse& inverse,
                  const DriveVector& force) const;
  /// Amplifier output k half-substeps into the period: the first-order force loop under a held
  /// command has an exact solution, so it is not integrated numerically.
  DriveVector forceAt(const DriveVector& start, const DriveVector& target, int half_steps) const {
    return target + (start - target) * decay_[static_cast<std::size_t>(half_steps)];
  }
  void measure();

  ArchiPlantTruth truth_;
  archi::ArchiModel model_;
  archi::ArchiDynamics dynamics_;  // kinematics, and the dynamics while the drive masses are equal
  bool equal_drive_masses_;
  DriveVector drive_mass_;        // m_c + m_a/2, each drive's (kg)
  Eigen::Vector3d nacelle_mass_;  // M_x's diagonal (kg, kg, kg·m²)
  ArchiPlantSettings settings_;
  double period_;
  double rate_;              // 1/period_
  double counts_per_metre_;  // 1/position_resolution
  double force_time_constant_;
  std::array<double, 201> decay_{};  // e^{−k h/2τ}, k half-substeps into the period
  // model_.drives' limits as vectors: four drives checked in one go at every RK4 stage.
  DriveVector stroke_min_, stroke_max_, max_speed_;
  DriveVector max_force_;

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
  PerDriveMassInverse per_drive_inverse_{};  // the same where the drive masses differ
  bool terms_fresh_ = false;                 // terms_ and mass_inverse_ are the current state's
  DriveFeedback feedback_;
  DriveVector previous_reading_ = DriveVector::Zero();
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace nacelle::plant
