// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-rt's machine for ARCHI: the state machine, the commands of every client, the
// setpoint (hold, jog, trajectory, stop), the controller, the safety supervisor, the drives,
// and the telemetry, event and status records, one control cycle at a time.
//
// RT thread: cycle() allocates nothing, locks nothing and makes no system call. It talks to
// clients only through the Segment, so a test can run it on a Segment in ordinary memory.

#include <array>

#include "config/archi_config.hpp"
#include "control/archi_controller.hpp"
#include "distribution/force_figures.hpp"
#include "drives/drive_interface.hpp"
#include "link/link_layout.hpp"
#include "machine/machine_base.hpp"
#include "machine/machine_settings.hpp"
#include "machine/strategy_comparison.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "telemetry/archi_channels.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/move_check.hpp"
#include "trajectory/stop_generator.hpp"

namespace nacelle::machine {

class ArchiMachine final : public MachineBase, private StrategyComparison::Host {
 public:
  using Record = telemetry::ArchiRecord;  ///< what its telemetry channels carry

  ArchiMachine(const config::ArchiConfig& config, const MachineSettings& settings,
               link::Segment& segment, drives::DriveInterface& drives);

  /// The record of the last cycle, as its channels published it.
  const Record& record() const noexcept { return record_; }

 private:
  // MachineBase's hooks.
  void hold(const archi::Pose& pose) override;
  archi::Pose estimatePose() const override { return controller_.estimate(); }
  bool canEnable(bool recovery, link::Reply& reply) override;
  void onReset() override;
  void onAbandon(const char* why) override;
  void onStateChange(MachineState next) override;

  // One handler per robot command (MachineBase dispatches); each replies through `reply`.
  void onJog(int client, const link::Command& c, std::int64_t now_ns, link::Reply& reply) override;
  /// What every move needs (Enabled, not in limit recovery, no move being checked).
  bool admitMove(link::Reply& reply) override;
  bool homeAt(const double* pose, char* why, std::size_t size) override;
  void onJogStep(int client, const link::Command& c, link::Reply& reply) override;
  void onMoveTo(int client, const link::Command& c, link::Reply& reply) override;
  /// "archi-paper" and "archi-paper-return": the paper's move and its way back.
  void onRunPreset(int client, const link::Command& c, std::string_view name,
                   link::Reply& reply) override;
  /// "strategy-comparison" (StrategyComparison): one move once per strategy.
  void onRunExperiment(int client, const link::Command& c, std::string_view name,
                       link::Reply& reply) override;
  /// "strategy" (0 two-arm, 1 min-2, 2 min-inf; blended in over the command's duration) and
  /// "preload" (N, two-arm's compression).
  void onSetSettings(const link::Command& c, link::Reply& reply) override;
  /// The preset move `name`; false if ARCHI has none of that name.
  static bool presetMove(std::string_view name, trajectory::CartesianMove& move);
  void onSetGains(const link::Command& c, link::Reply& reply) override;
  int excitationCoordinates() const override { return 3; }
  void onExcite(int client, const link::Command& c, const trajectory::FourierCoefficients& a,
                const trajectory::FourierCoefficients& b, link::Reply& reply) override;

  // Moves are checked a slice per cycle before they start; the reply waits for the verdict.
  void beginCheck(int client, std::uint64_t id,
                  const std::array<trajectory::CartesianMove, 2>& plan, int count,
                  bool reply = true);
  /// A slow move from the held pose to `target`; false if already there.
  bool approach(const archi::Pose& target, trajectory::CartesianMove& move) const;
  /// An approach from the held pose to `main`'s start if needed, then `main`; returns the count.
  int planTo(const trajectory::CartesianMove& main,
             std::array<trajectory::CartesianMove, 2>& plan) const;

  // The comparison experiment it hosts (StrategyComparison): one move once per strategy.
  void advanceComparison(std::int64_t now_ns);
  void failComparison(const char* why);
  void selectComparisonStrategy(distribution::Strategy strategy, double blend_time) override;
  int startComparisonMove(int client, std::uint64_t id,
                          const trajectory::CartesianMove& move) override;
  void returnForComparison(int client, std::uint64_t id, const archi::Pose& start) override;
  void comparisonEvent(link::EventLevel level, const char* text) override;
  void advanceCheck(std::int64_t now_ns);
  void onUnansweredRefusal(const char* text) override { failComparison(text); }
  void acceptMove(int client, const trajectory::CartesianMove& move, std::uint64_t id);

  // Motion.
  trajectory::CartesianSetpoint nextSetpoint(std::int64_t now_ns) override;

  // Safety.
  void supervise(const drives::DriveReadout& readout, const control::ControlOutput& out);

  // The cycle's steps (MachineBase::cycle's order); publish() writes the records.
  void readDrives(std::int64_t now_ns) override;
  void prepareSetpoint(std::int64_t now_ns) override;
  void control() override;
  void writeDrives() override;
  void publish(std::int64_t now_ns, const CycleTiming& timing) override;

  config::ArchiConfig config_;
  MachineSettings settings_;
  drives::DriveInterface& drives_;
  bool pulseAmplifierReset() override { return drives_.pulseFaultReset(); }
  bool amplifierResetPulsing() const override { return drives_.faultResetPulsing(); }
  archi::ArchiWorkspace workspace_;
  double fk_residual_ = 0.0;                                 ///< m, of this cycle's estimate
  archi::DriveVector applied_ = archi::DriveVector::Zero();  ///< N sent this cycle
  drives::DriveReadout readout_{};  ///< this cycle's, homing offsets applied
  bool valid_ = false;              ///< the controller's output this cycle may be sent
  /// Reference-pose homing: what is added to the drives' readings (m), and their readings
  /// without it this cycle.
  archi::DriveVector home_offset_ = archi::DriveVector::Zero();
  archi::DriveVector raw_position_ = archi::DriveVector::Zero();
  bool provisional_home_ = false;  ///< the unhomed robot's offsets are the reference pose's
  archi::ArchiDynamics dynamics_;
  control::ArchiController controller_;
  distribution::TwoArmLike check_two_arm_;
  distribution::MinEuclideanNorm check_min2_;
  distribution::MinInfinityNorm check_min_inf_;
  trajectory::MoveChecker checker_;

  // Motion state.
  archi::Pose hold_pose_ = archi::Pose::Zero();
  std::array<trajectory::CartesianMove, 2> moves_;  // a preset's approach and move
  int move_count_ = 0, move_index_ = 0;
  /// An identification excitation runs instead of moves_ (kTrajectory, move_time_ its clock).
  trajectory::CartesianExcitation excitation_;
  bool excitation_running_ = false;
  double move_time_ = 0.0;
  trajectory::JogGenerator jog_;

  // The move being checked.
  std::array<trajectory::CartesianMove, 2> pending_moves_;
  int pending_count_ = 0, pending_index_ = 0;
  bool pending_excitation_ = false;  ///< the check is of pending_excitation, not moves
  trajectory::CartesianExcitation pending_excitation;

  StrategyComparison comparison_;

  // Supervisor state.
  int saturated_cycles_ = 0;
  /// Enabled beyond a soft limit: only slow jogs that do not go further out, until inside.
  bool recovery_ = false;

  // The last finite feedback, for a cycle whose feedback is not.
  archi::DriveVector last_position_ = archi::DriveVector::Zero();
  archi::DriveVector last_velocity_ = archi::DriveVector::Zero();

  // Telemetry state.
  archi::Pose previous_velocity_ = archi::Pose::Zero();
  archi::Pose acceleration_stage_ = archi::Pose::Zero();  ///< the first of the two filters
  archi::Pose acceleration_estimate_ = archi::Pose::Zero();
  telemetry::ArchiRecord record_{};  ///< this cycle's, published as channels
  link::TelemetrySample sample_{};
  link::Status status_{};
};

}  // namespace nacelle::machine
