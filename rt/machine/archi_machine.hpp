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
#include "drives/drive_interface.hpp"
#include "link/link_layout.hpp"
#include "machine/cycle_timing.hpp"
#include "machine/machine_settings.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/move_check.hpp"
#include "trajectory/stop_generator.hpp"

namespace nacelle::machine {

using link::MachineState;
using link::MotionKind;

class ArchiMachine {
 public:
  ArchiMachine(const config::ArchiConfig& config, const MachineSettings& settings,
               link::Segment& segment, drives::DriveInterface& drives);

  /// One control cycle at CLOCK_MONOTONIC `now_ns`. RT thread.
  void cycle(std::int64_t now_ns, const CycleTiming& timing);

  /// Controlled stop and disable, as on SIGTERM; call cycle() until state() is Disabled.
  void requestShutdown();

  MachineState state() const { return state_; }
  double time() const { return static_cast<double>(cycle_) * period_; }

 private:
  // Commands (RT thread).
  void drainCommands(std::int64_t now_ns);
  void execute(int client, const link::Command& command, std::int64_t now_ns, link::Reply& reply);
  void reject(link::Reply& reply, link::RejectReason reason, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  // Moves are checked a slice per cycle before they start; the reply waits for the verdict.
  void beginCheck(int client, std::uint64_t id,
                  const std::array<trajectory::CartesianMove, 2>& plan, int count,
                  bool reply = true);
  /// A slow move from the held pose to `target`; false if already there.
  bool approach(const archi::Pose& target, trajectory::CartesianMove& move) const;
  /// An approach from the held pose to `main`'s start if needed, then `main`; returns the count.
  int planTo(const trajectory::CartesianMove& main,
             std::array<trajectory::CartesianMove, 2>& plan) const;

  // Comparison runs: one move once per strategy, back to the start between runs.
  void advanceComparison(std::int64_t now_ns);
  void measureComparison(const drives::DriveReadout& readout, const control::ControlOutput& out);
  void failComparison(const char* why);
  void advanceCheck();
  void answerPending(link::Reply& reply);
  void cancelPending(const char* why);
  void acceptMove(int client, const trajectory::CartesianMove& move, std::uint64_t id);

  // Motion.
  trajectory::CartesianSetpoint nextSetpoint(std::int64_t now_ns);
  void startStop(bool disable_after, const char* why);
  void hold(const archi::Pose& pose);
  void fault(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void enterState(MachineState next);
  bool ownerAlive(std::int64_t now_ns) const;
  void finishMotion(std::uint32_t result);

  // Safety.
  void supervise(const drives::DriveReadout& readout, const control::ControlOutput& out);

  // Records.
  void event(link::EventLevel level, std::uint32_t code, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  void publish(std::int64_t now_ns, const CycleTiming& timing, const drives::DriveReadout& readout,
               const control::ControlOutput& out);

  config::ArchiConfig config_;
  MachineSettings settings_;
  link::Segment& segment_;
  drives::DriveInterface& drives_;
  double period_;
  archi::ArchiWorkspace workspace_;
  archi::ArchiDynamics dynamics_;
  control::ArchiController controller_;
  distribution::TwoArmLike check_two_arm_;
  distribution::MinEuclideanNorm check_min2_;
  distribution::MinInfinityNorm check_min_inf_;
  trajectory::MoveChecker checker_;

  std::uint64_t cycle_ = 0;
  MachineState state_ = MachineState::kDisabled;
  MotionKind motion_ = MotionKind::kNone;
  char fault_text_[link::kTextSize] = {};
  bool drives_enabled_ = false;
  bool shutdown_ = false;

  // Motion state.
  trajectory::CartesianSetpoint setpoint_;
  archi::Pose hold_pose_ = archi::Pose::Zero();
  std::array<trajectory::CartesianMove, 2> moves_;  // a preset's approach and move
  int move_count_ = 0, move_index_ = 0;
  double move_time_ = 0.0;
  trajectory::JogGenerator jog_;
  int jog_axis_ = 0;
  double jog_velocity_ = 0.0;
  std::int64_t jog_deadline_ns_ = 0;
  trajectory::StopGenerator stop_;
  bool disable_after_stop_ = false;
  int owner_ = -1;
  std::uint32_t owner_generation_ = 0;
  std::uint64_t motion_id_ = 0;
  std::uint32_t motion_result_ = 0;
  std::uint64_t motions_completed_ = 0;

  // The move being checked.
  std::array<trajectory::CartesianMove, 2> pending_moves_;
  int pending_count_ = 0, pending_index_ = 0, pending_client_ = -1;
  std::uint32_t pending_generation_ = 0;
  std::uint64_t pending_id_ = 0;
  archi::Pose pending_from_ = archi::Pose::Zero();
  bool reply_deferred_ = false;
  bool pending_reply_ = true;

  struct Comparison {
    bool active = false;
    int run = 0, phase = 0, measure_index = 0, client = -1;
    std::uint32_t generation = 0;
    std::uint64_t id = 0;
    trajectory::CartesianMove move;
    archi::Pose start = archi::Pose::Zero();
    distribution::Strategy original = distribution::Strategy::kMinEuclideanNorm;
    double sum_squares = 0.0;
    bool measuring = false;
  } comparison_;
  link::ComparisonState comparison_state_ = link::ComparisonState::kNone;
  std::uint64_t comparison_id_ = 0;
  std::array<link::ComparisonRun, 3> comparison_results_{};
  int comparison_runs_done_ = 0;
  archi::Pose comparison_end_ = archi::Pose::Zero();
  char comparison_text_[link::kTextSize] = {};

  // Supervisor state.
  int saturated_cycles_ = 0;
  bool initialised_ = false;

  // Telemetry state.
  archi::Pose previous_velocity_ = archi::Pose::Zero();
  archi::Pose acceleration_estimate_ = archi::Pose::Zero();
  link::TelemetrySample sample_{};
  link::Status status_{};
  link::Event event_{};
  link::Reply reply_{};
};

}  // namespace nacelle::machine
