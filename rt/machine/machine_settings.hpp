// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Limits and timeouts of nacelle-rt's state machine and safety supervisor.

#include "robots/planar_pose.hpp"

namespace nacelle::machine {

struct MachineSettings {
  double watchdog_timeout = 0.25;        ///< s of silence from the motion's owner before a stop
  double amplifier_ready_timeout = 0.2;  ///< s from the enables out to every amplifier ready
  double jog_timeout = 0.2;              ///< s a jog command stays valid (dead-man)
  planar::Pose jog_acceleration{2.0, 2.0, 10.0};  ///< m/s², m/s², rad/s²
  planar::Pose jog_max_speed{0.5, 0.5, 3.0};      ///< m/s, m/s, rad/s
  double drive_jog_max_speed = 0.5;               ///< m/s
  /// Controlled stops (abort, watchdog, e-stop) decelerate at this, per axis.
  planar::Pose stop_deceleration{20.0, 20.0, 80.0};
  double following_error_trip = 5e-3;         ///< m
  double following_error_trip_theta = 0.035;  ///< rad (2°)
  /// m inside each stroke end: the soft limits. Jogs stop softly at them, moves and enabling
  /// are refused beyond them.
  double stroke_margin = 2e-3;
  /// m of forward-kinematics residual (how far the four drive positions are from agreeing on
  /// one pose) above which an enable is refused: a drive offset or scale that disagrees with
  /// the others (set while disabled) would otherwise be held by forces fighting each other.
  double max_enable_residual = 2e-3;
  /// m a measured carriage may pass its soft limit (following error) before the supervisor
  /// faults: the commanded motion never goes beyond the soft limit itself.
  double stroke_trip_tolerance = 1e-3;
  /// Jog speed limits in limit recovery (enabled beyond a soft limit).
  planar::Pose recovery_jog_speed{0.02, 0.02, 0.1};  ///< m/s, m/s, rad/s
  double recovery_drive_jog_speed = 0.02;            ///< m/s
  /// What SetGains accepts: a controller slower or less damped than this cannot hold the
  /// robot on its moves (at 0.01 Hz or zeta 0.1 the drives fault at 1.6 m/s).
  double min_natural_frequency = 5.0, max_natural_frequency = 60.0;  ///< Hz
  double min_damping_ratio = 0.5, max_damping_ratio = 2.0;
  double speed_trip_factor = 1.05;     ///< × each drive's speed limit
  double saturation_trip_time = 0.05;  ///< s at the force limit before a fault
  double max_preload = 300.0;          ///< N
  double max_blend_time = 2.0;         ///< s
  double max_move_duration = 600.0;    ///< s
  /// s: a move must last two control periods at least; shorter (a denormal 5e-324 s) it is a
  /// jump, not a move, whatever its speeds compute to.
  double min_move_duration = 0.001;
  double approach_speed = 0.2;           ///< m/s for the approach of a preset
  double approach_rotation_speed = 1.0;  ///< rad/s
};

}  // namespace nacelle::machine

namespace nacelle::machine {

/// DexTAR's limits: the same state machine, its own numbers.
struct DextarMachineSettings {
  double watchdog_timeout = 0.25;        ///< s
  double amplifier_ready_timeout = 0.2;  ///< s from the enables out to both amplifiers ready
  double jog_timeout = 0.2;              ///< s (dead-man)
  double jog_acceleration = 1.0;         ///< m/s² of the end effector
  double jog_max_speed = 0.2;            ///< m/s
  double motor_jog_max_speed = 2.0;      ///< rad/s
  double stop_deceleration = 10.0;       ///< m/s² for controlled stops
  double following_error_trip = 0.0524;  ///< rad (3°) between q and q_d
  double motor_speed_trip = 40.0;        ///< rad/s
  double saturation_trip_time = 0.05;    ///< s at the torque limit before a fault
  /// Type 1 margin: |det B| normalised (0 on a leg singularity) must stay above this.
  double type1_margin = 0.1;
  double max_move_duration = 600.0;  ///< s
  double min_move_duration = 0.001;  ///< s: two control periods at least
  double approach_speed = 0.1;       ///< m/s to the crossing's start
  /// Moves and jogs keep |δ| at least this many times αε (the blend's outer edge) away.
  double singular_zone_factor = 1.0;
  double max_eta = 4.0;  ///< N·m per motor
  /// What SetGains accepts (the joint error dynamics; the identified model runs at 10 Hz).
  double min_natural_frequency = 2.0, max_natural_frequency = 30.0;  ///< Hz
  double min_damping_ratio = 0.5, max_damping_ratio = 2.0;
};

}  // namespace nacelle::machine
