// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-rt's machine for DexTAR: the same state machine, commands and safety as ARCHI's, for
// a five-bar with two motors that changes assembly mode by crossing its Type 2 singularity.
// Ordinary moves and jogs stay out of the singular zone (|δ| ≥ αε); only the planned crossing
// (preset dextar-crossing) goes through it.
//
// RT thread: cycle() allocates nothing, locks nothing and makes no system call. The crossing
// trajectory is planned once, at construction.

#include "config/dextar_config.hpp"
#include "control/five_bar_controller.hpp"
#include "drives/motor_interface.hpp"
#include "link/link_layout.hpp"
#include "machine/machine_base.hpp"
#include "machine/machine_settings.hpp"
#include "telemetry/dextar_channels.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/crossing_trajectory.hpp"
#include "trajectory/five_bar_move_check.hpp"
#include "trajectory/stop_generator.hpp"

namespace nacelle::machine {

class DextarMachine final : public MachineBase {
 public:
  using Record = telemetry::DextarRecord;  ///< what its telemetry channels carry

  DextarMachine(const config::DextarConfig& config, const DextarMachineSettings& settings,
                link::Segment& segment, drives::MotorInterface& motors);

  const trajectory::CrossingTrajectory& crossing() const { return crossing_; }
  const control::FiveBarController& controller() const { return controller_; }

  /// The record of the last cycle, as its channels published it.
  const Record& record() const noexcept { return record_; }

 private:
  struct Piece {  // one piece of a planned motion
    bool crossing = false;
    double crossing_from = 0.0;  ///< s into the crossing trajectory where this piece starts
    trajectory::CartesianMove move;
  };

  // MachineBase's hooks.

  // One handler per robot command (MachineBase dispatches); each replies through `reply`.
  void onJog(int client, const link::Command& c, std::int64_t now_ns, link::Reply& reply) override;
  /// What every move needs: Enabled, and no limit switch open.
  bool admitMove(link::Reply& reply) override;
  /// While a limit switch is open, only in recovery: motor jogs away from it.
  bool canEnable(bool recovery, link::Reply& reply) override;
  bool homeAt(const double* pose, char* why, std::size_t size) override;
  bool startSwitchHoming(int client, std::uint64_t id, link::Reply& reply) override;
  /// One cycle of a switch homing: the motor jog it asks for, from this cycle's switches.
  void advanceSwitchHoming(const drives::MotorReadout& readout,
                           const five_bar::Joints& previous_raw, std::int64_t now_ns);
  /// Motor `m` latched: the next motor's search, or (the last) the ramp down to rest.
  void latched(int m, std::int64_t now_ns);
  void onJogStep(int client, const link::Command& c, link::Reply& reply) override;
  void onMoveTo(int client, const link::Command& c, link::Reply& reply) override;
  /// "dextar-crossing": the paper's round trip through the Type 2 singularity.
  void onRunPreset(int client, const link::Command& c, std::string_view name,
                   link::Reply& reply) override;
  void onSetGains(const link::Command& c, link::Reply& reply) override;
  /// "eta1", "eta2" (N·m, the overconstraint) and "epsilon", "alpha" (the multi-model blend),
  /// only while not moving; a pair's other half keeps its value.
  void onSetSettings(const link::Command& c, link::Reply& reply) override;
  int excitationCoordinates() const override { return 2; }
  void onExcite(int client, const link::Command& c, const trajectory::FourierCoefficients& a,
                const trajectory::FourierCoefficients& b, link::Reply& reply) override;
  /// A move from the held point to `goal`, checked, then started for `client` if it passes;
  /// the reply waits for the check.
  void startMove(int client, std::uint64_t id, const five_bar::Point& goal,
                 trajectory::ProfileKind profile, double duration);
  /// Moving or stopping: gains, η and the blend change only otherwise.
  bool moving() const;
  void hold(const planar::Pose& at) override;
  planar::Pose estimatePose() const override;
  void onReset() override;
  void onAbandon(const char* why) override;

  /// Checks `plan`'s moves (reach, the singular zone, Type 1, the torque limit) a slice per
  /// cycle, for `client`'s command `id`, then starts it; the reply waits for the verdict. A
  /// crossing piece was checked once at start-up.
  void beginCheck(int client, std::uint64_t id, const Piece* plan, int count);
  /// The same for an identification excitation, from the held point.
  void beginExcitationCheck(int client, std::uint64_t id,
                            const trajectory::FiveBarExcitation& excitation);
  /// One cycle's slice of the check under way; the motion starts, or the refusal goes, once
  /// it is done.
  void advanceCheck(std::int64_t now_ns);
  /// The next move of the pending plan to check, from `from`; false when none is left.
  bool checkNextPiece(int from);
  void onStateChange(MachineState next) override;
  /// Whether a motion may pass `c`: reachable, away from Type 1, in the current assembly mode,
  /// and |δ| ≥ `min_delta` (the zone's edge, or less for a motion that starts inside the zone
  /// and leaves it); the reason in `why` when not.
  bool poseAllowed(const five_bar::Point& c, double min_delta, char* why, std::size_t size) const;
  /// The |δ| a motion starting at `c` must keep: the zone's edge, or |δ(c)| when the robot is
  /// already inside (a stop there, or the drives disabled there), so that it may only leave.
  double minDeltaFrom(const five_bar::Point& c) const;
  /// End-effector jog velocity for a jog of `axis` (0-1 x, y; 3-4 motors) at `at`.
  five_bar::Point jogVelocity(int axis, double velocity, const five_bar::Point& at) const;
  void startMotion(int client, std::uint64_t id, MotionKind kind);
  trajectory::CartesianSetpoint nextSetpoint(std::int64_t now_ns) override;
  void supervise(const drives::MotorReadout& readout, const control::FiveBarControlOutput& out);
  // The cycle's steps (MachineBase::cycle's order); publish() writes the records.
  void readDrives(std::int64_t now_ns) override;
  void prepareSetpoint(std::int64_t now_ns) override;
  void control() override;
  void writeDrives() override;
  void publish(std::int64_t now_ns, const CycleTiming& timing) override;
  double zone() const;  ///< |δ| that moves and jogs must keep
  /// The move check's limits from the settings and the current blend.
  trajectory::FiveBarCheckLimits checkLimits() const;

  config::DextarConfig config_;
  DextarMachineSettings settings_;
  drives::MotorInterface& motors_;
  bool pulseAmplifierReset() override { return motors_.pulseFaultReset(); }
  bool amplifierResetPulsing() const override { return motors_.faultResetPulsing(); }
  five_bar::Point truth_ = five_bar::Point::Zero();  ///< the simulation's platform, if known
  five_bar::Joints last_position_ = five_bar::Joints::Zero();  ///< the last finite angles
  five_bar::Joints applied_ = five_bar::Joints::Zero();        ///< N·m sent this cycle
  drives::MotorReadout readout_{};  ///< this cycle's, homing offsets applied
  bool valid_ = false;              ///< the controller's output this cycle may be sent
  bool switch_recovery_ = false;    ///< enabled with a limit switch open: motor jogs away only
  /// Reference-pose homing: what is added to the motors' readings (rad), and their readings
  /// without it this cycle.
  five_bar::Joints home_offset_ = five_bar::Joints::Zero();
  five_bar::Joints raw_position_ = five_bar::Joints::Zero();
  bool provisional_home_ = false;
  /// LinuxCNC's sequence, a motor at a time: search towards the switch, back off slowly until it
  /// releases (the latch: that reading is home_switch_position), with home_use_index on slowly
  /// to the encoder's index (then the index is home_switch_position), then the next motor; once
  /// both are latched and at rest, the final move to the reference pose.
  struct SwitchHoming {
    bool active = false;
    int motor = 0;
    bool latching = false;
    bool awaiting_index = false;  ///< released, the index armed: backing off until it comes
    bool finishing = false;       ///< both latched: the jog ramps down, then the offsets apply
    double start = 0.0;           ///< rad, the motor's raw reading when its search began
    double index_start = 0.0;     ///< rad, the raw reading when the index was armed
    five_bar::Joints latch = five_bar::Joints::Zero();  ///< raw readings at each latch
    int client = -1;  ///< whose home command it is: the final move reports to it
    std::uint64_t id = 0;
  } switch_homing_;
  bool final_move_pending_ = false;  ///< homed by switches: the final move starts once estimated
  /// LinuxCNC's final move: from the homed estimate to the reference pose.
  void startFinalMove();
  bool truth_known_ = false;
  control::FiveBarController controller_;
  trajectory::CrossingTrajectory crossing_;
  bool crossing_ok_ = false;
  char crossing_problem_[link::kTextSize] = {};

  int restart_mode_ = 1;  ///< assembly mode the estimate starts from (see cycle())

  // The motion being checked, a slice per cycle (kCheckSlice instants), as plan_ will hold it.
  trajectory::FiveBarMoveChecker checker_;
  Piece pending_plan_[2];
  int pending_count_ = 0, pending_piece_ = 0;
  bool pending_is_excitation_ = false;
  trajectory::FiveBarExcitation pending_excitation_;

  five_bar::Point hold_point_ = five_bar::Point::Zero();
  Piece plan_[2];
  int plan_count_ = 0, plan_index_ = 0;
  /// An identification excitation runs instead of plan_ (kTrajectory, plan_time_ its clock).
  trajectory::FiveBarExcitation excitation_;
  bool excitation_running_ = false;
  double plan_time_ = 0.0;
  trajectory::JogGenerator jog_;
  double jog_min_delta_ = 0.0;
  int saturated_cycles_ = 0;
  int desired_mode_ = 1;  ///< the assembly mode the setpoint is in

  five_bar::Point previous_velocity_ = five_bar::Point::Zero();
  five_bar::Point acceleration_estimate_ = five_bar::Point::Zero();
  telemetry::DextarRecord record_{};  ///< this cycle's, published as channels
  link::TelemetrySample sample_{};
  link::Status status_{};
};

}  // namespace nacelle::machine
