// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What nacelle-rt's machines for ARCHI and DexTAR share: the state machine (Disabled, Enabled,
// Moving, Stopping, Fault), the commands every robot answers alike (enable, disable, e-stop,
// reset, abort), draining the clients' command rings, motion ownership and the watchdog,
// controlled stops, latched faults, events, and the common telemetry and status fields. A
// robot's machine adds its controller, motions, checks and supervisor through the hooks.
// The state is the base's own: a robot reads it through the accessors and changes it only
// through the calls below (setpoint, hold, motions, stops, faults), so that the same machine can
// be hosted by nacelle-rt and by the HAL component without a robot bypassing its rules.
//
// RT thread: nothing here allocates, locks or makes a system call.

#include <atomic>
#include <cstdarg>
#include <cstdint>
#include <string_view>

#include "link/command_names.hpp"
#include "link/link_layout.hpp"
#include "machine/cycle_timing.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/excitation.hpp"
#include "trajectory/stop_generator.hpp"

namespace nacelle::machine {

using link::MachineState;
using link::MotionKind;

class MachineBase {
 public:
  /// One control cycle at CLOCK_MONOTONIC `now_ns`: what a host (nacelle-rt's loop, HAL's
  /// thread) calls every period. One order for every robot (ros2_control's read → update →
  /// write): the robot reads its drives (readDrives); the base takes the shutdown request, the
  /// commands and the watchdog; the robot readies what its setpoint depends on (a slice of a
  /// pending move check, an experiment's next run: prepareSetpoint) and gives the setpoint
  /// (nextSetpoint), runs its controller and supervises (control), writes its drives
  /// (writeDrives) and publishes its record (publish); the cycle is counted. RT thread.
  void cycle(std::int64_t now_ns, const CycleTiming& timing);
  MachineState state() const { return state_; }
  /// s since the first cycle: cycles × period on the cycles' clock, else the wall clock's.
  double time() const {
    return clock_ == Clock::kWallClock && first_cycle_ns_ >= 0
               ? 1e-9 * static_cast<double>(now_ns_ - first_cycle_ns_)
               : static_cast<double>(cycle_) * period_;
  }
  /// How the robot's motions advance. kCycles: one period a cycle, whenever it runs (a
  /// simulated robot lives on the loop's cycles, so a late cycle delays the simulated world
  /// too). kWallClock: by the time since the last cycle (a real robot does not wait: a late
  /// cycle is late for it too, and HAL's catch-up calls advance by what little time passed).
  /// The safety timers run on CLOCK_MONOTONIC either way.
  enum class Clock { kCycles, kWallClock };
  void setClock(Clock clock) { clock_ = clock; }
  /// Controlled stop and disable, as on SIGTERM; call cycle() until drivesOff().
  void requestShutdown() { shutdown_ = true; }
  /// Commissioning mode, for a newly wired robot's first power-up (the config's
  /// hardware.commissioning): each drive's force (torque) sent is at most `share` of its limit,
  /// jogs at most `share` of their speed, and no moves, until the operator leaves the mode
  /// (kCommissioning). Before the first cycle.
  void setCommissioning(double share);
  /// The share in force, 0 out of commissioning mode.
  double commissioning() const { return commissioning_; }
  /// Incremental encoders (hardware.homing: reference-pose): the machine starts not homed,
  /// taking the robot to rest at its reference pose, with slow drive-space jogs only and no
  /// moves until homed (kHome). Before the first cycle.
  void requireHoming(link::HomingMethod method = link::HomingMethod::kReferencePose) {
    needs_homing_ = true;
    homed_ = false;
    homing_method_ = method;
  }
  bool homed() const { return homed_; }
  /// Times the segment header was found overwritten and restored. Any thread.
  std::uint64_t headerRepairs() const { return header_repairs_.load(std::memory_order_relaxed); }
  /// The thread that runs the cycles missed `gap_ns` of them (a HAL thread stopped or starved):
  /// with the drives on, the robot ran unsupervised that long, a fault at the next cycle.
  /// RT-safe.
  void threadStalled(std::int64_t gap_ns) { stall_ns_ = gap_ns; }
  /// Its host (nacelle-hal) is gone: a controlled stop, drives off, and no enable ever again in
  /// this machine's life (nobody would be there to stop it). RT-safe.
  void orphan() {
    orphaned_ = true;
    shutdown_ = true;
  }
  /// The drives are switched off (Disabled, Fault, or an e-stop whose stop has ended).
  bool drivesOff() const { return !drives_enabled_; }
  /// The hardware e-stop chain (HAL's estop-ok pin), before each cycle(): its opening latches
  /// the e-stop in that cycle, and Reset is refused while it stays open. Fail-safe: a broken
  /// chain reads open.
  void setEstopChain(bool closed);
  /// The segment guard's handle of the mapping this machine runs on (SegmentOwner::guard()):
  /// each repair of its file is an e-stop, since the file's pages (client slots, the e-stop
  /// word, the rings) were lost with it.
  void watchSegmentFile(int guard_handle);
  /// What the real-time setup obtained, for the status block and telemetry (kRt* flags).
  void setRealtime(std::uint32_t flags, int priority, int cpu) {
    rt_flags_ = flags;
    rt_priority_ = priority;
    rt_cpu_ = cpu;
  }

 protected:
  /// `effort` as sent in commissioning mode: each component within ± its share of `limit`.
  template <class Vector>
  Vector commissioned(const Vector& effort, double limit) const {
    if (commissioning_ <= 0.0) return effort;
    Vector out = effort;
    const double cap = commissioning_ * limit;
    for (int i = 0; i < static_cast<int>(out.size()); ++i)
      out[i] = out[i] > cap ? cap : out[i] < -cap ? -cap : out[i];
    return out;
  }
  /// A jog speed limit as commissioning mode scales it.
  double commissionedSpeed(double limit) const {
    return commissioning_ > 0.0 ? commissioning_ * limit : limit;
  }

  MachineBase(link::Segment& segment, double period, double watchdog_timeout, double jog_timeout,
              const planar::Pose& stop_deceleration);
  virtual ~MachineBase() = default;
  MachineBase(const MachineBase&) = delete;
  MachineBase& operator=(const MachineBase&) = delete;

  // ---- hooks of a robot's machine: one handler per robot command (the base dispatches,
  // after the commands every robot answers alike). `reply` is accepted on entry.
  virtual void onJog(int client, const link::Command& c, std::int64_t now_ns,
                     link::Reply& reply) = 0;
  /// What every move needs before its own checks; false with the reason in `reply`.
  virtual bool admitMove(link::Reply& reply) = 0;
  virtual void onJogStep(int client, const link::Command& c, link::Reply& reply) = 0;
  virtual void onMoveTo(int client, const link::Command& c, link::Reply& reply) = 0;
  /// kRunPreset: the preset `name`, if this robot has one of that name (else refuse it).
  virtual void onRunPreset(int client, const link::Command& c, std::string_view name,
                           link::Reply& reply) = 0;
  virtual void onSetGains(const link::Command& c, link::Reply& reply) = 0;
  /// kSetSettings whose every name is one of this robot's kSetting channels, given once, and
  /// every value finite (the base checked that): check them together, apply all or none.
  virtual void onSetSettings(const link::Command& c, link::Reply& reply) {
    (void)c;
    reject(reply, link::RejectReason::kUnsupported, "this robot has no setting to change");
  }
  /// kRunExperiment `name`, if this robot hosts one of that name (else refuse it).
  virtual void onRunExperiment(int client, const link::Command& c, std::string_view name,
                               link::Reply& reply) {
    (void)client;
    (void)c;
    reject(reply, link::RejectReason::kUnsupported, "this robot%s runs no experiment '%.*s'",
           robot_tag_, static_cast<int>(name.size()), name.data());
  }
  /// The coordinates of this robot's identification excitation (kExcitationSeries axes): 0
  /// refuses excitations.
  virtual int excitationCoordinates() const { return 0; }
  /// kExcite: the series this client sent (rows: coordinates, columns: harmonics), checked
  /// for shape only; the robot's machine checks and runs the rest.
  virtual void onExcite(int client, const link::Command& c,
                        const trajectory::FourierCoefficients& a,
                        const trajectory::FourierCoefficients& b, link::Reply& reply) {
    (void)client;
    (void)c;
    (void)a;
    (void)b;
    reject(reply, link::RejectReason::kUnsupported, "this robot runs no excitation");
  }
  /// Hold at `pose` (θ unused on DexTAR): setpoint at rest there, motion Hold.
  virtual void hold(const planar::Pose& pose) = 0;
  /// The pose the robot is at now, by the controller's estimate.
  virtual planar::Pose estimatePose() const = 0;
  /// Homing by reference pose: the robot rests at `pose` (x, y, θ; DexTAR x, y); the drive
  /// offsets follow from the inverse kinematics of it. False with the reason in `why`.
  /// Homing by switches (Command::flags 1): starts the search for `client`'s command `id`,
  /// enabled and at rest; false with the reason in `reply`.
  virtual bool startSwitchHoming(int client, std::uint64_t id, link::Reply& reply) {
    (void)client;
    (void)id;
    reject(reply, link::RejectReason::kUnsupported,
           "no switch homing for this robot: home by reference pose");
    return false;
  }
  /// The robot is homed now (a switch homing ended): re-estimate from the homed positions.
  void markHomed(const char* how) {
    homed_ = true;
    initialised_ = false;
    event(link::EventLevel::kInfo, 0, "homed: %s", how);
  }
  virtual bool homeAt(const double* pose, char* why, std::size_t size) {
    (void)pose;
    std::snprintf(why, size, "this robot cannot be homed");
    return false;
  }
  /// Whether the drives may be enabled here (`recovery`: beyond a soft limit, for slow jogs
  /// back inside); false with the reason in `reply`.
  virtual bool canEnable(bool recovery, link::Reply& reply) {
    (void)recovery;
    (void)reply;
    return true;
  }
  /// After a reset from Fault: re-estimate from scratch on the next cycle.
  virtual void onReset() {}
  /// Pulses the drives' fault-reset outputs; false if they have none.
  virtual bool pulseAmplifierReset() { return false; }
  /// The pulse is still high (or about to be): the reset waits for its end.
  virtual bool amplifierResetPulsing() const { return false; }
  /// A motion is abandoned (stop or fault): cancel what depends on it.
  virtual void onAbandon(const char* why) { (void)why; }
  /// Entering `next` (ARCHI cancels a move still being checked).
  virtual void onStateChange(MachineState next) { (void)next; }

  // ---- the amplifiers
  /// Drives (motors) numbered from 1 in what the operator reads: "drive 3", "motor 2".
  void setAmplifiers(std::uint32_t all, const char* noun, double ready_timeout) {
    all_amplifiers_ = all;
    amplifier_noun_ = noun;
    ready_timeout_ns_ = static_cast<std::int64_t>(ready_timeout * 1e9);
  }
  /// The amplifiers' signals read this cycle (bit i: drive i + 1). An enable completes once all
  /// report ready, or faults naming the first that did not within the timeout; a fault or a
  /// lost ready while on faults the machine naming the drive. Call after reading the drives.
  void superviseAmplifiers(std::uint32_t ready, std::uint32_t faulted, std::int64_t now_ns);
  /// The hardware limit switches (bit i: drive i + 1 open at that end): one that opens while
  /// the drives are on faults the machine naming the drive and the end.
  void superviseLimitSwitches(std::uint32_t min_open, std::uint32_t max_open);
  std::uint32_t limitSwitchesOpen() const { return switch_min_open_ | switch_max_open_; }
  /// While a switch is open, an enable only in recovery (to jog away from it); false with the
  /// reason in `reply`.
  bool switchesAllowEnable(bool recovery, link::Reply& reply);
  /// A drive moving at `velocity[i]` (count of them) heads for a switch that is open; `why`
  /// says which.
  bool headsIntoOpenSwitch(const double* velocity, int count, char* why, std::size_t size) const;
  /// Non-finite values of `count` drives (`what`: "position", ...) fault the machine naming the
  /// drive, and are replaced by `last_good`; the finite ones become `last_good`. False if any
  /// was not finite.
  bool keepFinite(double* values, double* last_good, int count, const char* what);

  /// The channel tables just declared (ChannelDeclaration::publish(): the telemetry's, and the
  /// experiment report's if the robot has one) are kept as the machine's: another process that
  /// overwrites one gets it back within a second. Before the first cycle.
  void keepChannelTable();
  /// Whether `name` is one of the settings (kSetting channels) the machine declared.
  bool declaresSetting(std::string_view name) const;

  // ---- the cycle's robot steps, in cycle()'s order
  /// Reads the drives into what the controller takes (finite values kept, amplifiers and limit
  /// switches supervised, homing offsets), and initialises the estimate at the first cycle.
  virtual void readDrives(std::int64_t now_ns) = 0;
  /// What the next setpoint depends on besides the motion: a slice of a move check under way
  /// (the motion starts once it passes), an experiment's next run.
  virtual void prepareSetpoint(std::int64_t now_ns) { (void)now_ns; }
  /// The setpoint of this cycle's motion (MotionKind): holding, jogging, a trajectory, a stop.
  virtual trajectory::CartesianSetpoint nextSetpoint(std::int64_t now_ns) = 0;
  /// The controller's step to setpoint(), and the supervision of what it made.
  virtual void control() = 0;
  /// The commands to the drives (commissioning's cap applied), enabled or not.
  virtual void writeDrives() = 0;
  /// The cycle's record: its channels into a sample (publishTelemetry), the status block.
  virtual void publish(std::int64_t now_ns, const CycleTiming& timing) = 0;

  // ---- the cycle's common steps
  /// Shutdown request, commands, watchdog; call first in a cycle.
  void beginCycle(std::int64_t now_ns);
  /// The setpoint of a controlled stop; at its end, hold (and disable if asked).
  trajectory::CartesianSetpoint stepStop();
  /// A jog whose stopping point broke a limit (`why`): a controlled stop from `next`.
  trajectory::CartesianSetpoint stopJogAtLimit(const trajectory::CartesianSetpoint& next,
                                               const char* why);
  /// The motion reached its end at `at`: done, hold there, Enabled.
  trajectory::CartesianSetpoint completeMotion(const planar::Pose& at);
  /// Cycle, time, state, motion, timing into a telemetry sample.
  void fillTelemetry(link::TelemetrySample& s, const CycleTiming& timing) const;
  /// Everything but the robot's own fields into the status block.
  void fillStatus(link::Status& s, std::int64_t now_ns, const CycleTiming& timing) const;
  /// Into the segment, with the sequence numbers kept here, out of clients' reach.
  void publishTelemetry(const link::TelemetrySample& s) {
    segment_.telemetry.publishAt(telemetry_count_++, s);
  }
  /// The status block, then the replies of this cycle: a client that has its reply finds the
  /// status already showing what the command did.
  void writeStatus(const link::Status& s) {
    segment_.status.write(s, status_sequence_);
    flushReplies();
  }
  /// A reply to client `client`, sent once this cycle's status is written.
  void queueReply(int client, const link::Reply& reply);

  // ---- commands
  static void reject(link::Reply& reply, link::RejectReason reason, const char* format, ...)
      __attribute__((format(printf, 3, 4)));
  /// The reply to the command being executed is sent later (a move being checked).
  void deferReply() { reply_deferred_ = true; }

  // ---- a motion checked a slice per cycle before it starts (heavy work stays out of any one
  // cycle: a whole check in one took up to a quarter of DexTAR's period)
  /// Who waits for the check under way: the command's client, its slot's generation, the
  /// command, whether a reply is owed (a comparison's own moves owe none), and the pose the
  /// motion was planned from (it starts only from there).
  struct PendingCheck {
    int client = -1;
    std::uint32_t generation = 0;
    std::uint64_t id = 0;
    bool reply = true;
    planar::Pose from = planar::Pose::Zero();
  };
  /// A check begins for `client`'s command `id`, planned from `from`: its reply is deferred.
  void beginPendingCheck(int client, std::uint64_t id, const planar::Pose& from, bool reply);
  bool checkPending() const { return pending_check_.client >= 0; }
  const PendingCheck& pendingCheck() const { return pending_check_; }
  /// Whether the check may go on this cycle: false (and the check cancelled) once its client
  /// has gone, whose motion must never start for nobody nor for the slot's next owner.
  bool pendingCheckGoesOn(std::int64_t now_ns);
  /// The check's verdict for whoever waits (the motion itself the robot has started); ends it.
  void answerPendingCheck(link::Reply& reply);
  /// Refuses the check under way, if any, saying `why`; ends it.
  void cancelPendingCheck(const char* why);
  /// The pending-check refusal nobody waited for (a comparison's own move): the robot's to act on.
  virtual void onUnansweredRefusal(const char* text) { (void)text; }
  /// Accepted, or refused because the machine left Enabled or moved from where the motion was
  /// planned while it was checked: the reply once a check has found nothing against it.
  link::Reply checkedReply(const planar::Pose& hold);

  // ---- checks every robot makes alike
  /// kSetSettings' checks every robot shares (names declared, each once, values finite).
  bool admitSettings(const link::Command& c, link::Reply& reply);
  /// A gains command: finite, natural frequency from `f_min` to min(`f_max`, rate / 10) Hz,
  /// damping from `zeta_min` to `zeta_max`; false with the reason in `reply`.
  static bool gainsInRange(const link::Command& c, double f_min, double f_max, double zeta_min,
                           double zeta_max, double rate, link::Reply& reply);
  /// A gains command in range (gainsInRange) and the robot at rest (not `busy`): true, and the
  /// change in the event log, for the robot to apply them; false with the reason in `reply`.
  bool admitGains(const link::Command& c, double f_min, double f_max, double zeta_min,
                  double zeta_max, double rate, bool busy, link::Reply& reply);
  /// False, refusing in `reply`, while another motion is being checked.
  bool noCheckPending(link::Reply& reply);
  /// The excitation that starts now, in the event log.
  template <class Excitation>
  void excitationStarted(const Excitation& e) {
    event(link::EventLevel::kInfo, 0,
          "identification excitation started: %d period%s of %.3g s, %d harmonics", e.periods,
          e.periods == 1 ? "" : "s", e.period, e.harmonics());
  }
  /// The telemetry's excitation period: 1 to `periods` for `time` into a running excitation of
  /// `period` s, 0 when none runs.
  std::uint32_t excitationPeriod(bool running, double time, double period, int periods) const;
  /// A move command's pose and duration finite, its duration from `min_duration` to
  /// `max_duration` and its profile one of the three; false with the reason in `reply`.
  static bool moveTimingOk(const link::Command& c, double min_duration, double max_duration,
                           link::Reply& reply);
  /// How long a jog step of c.step at c.velocity takes as a quintic (at least 50 ms); false
  /// with the reason in `reply` when more than `max_duration` (a vanishing speed). `unit`: the
  /// step's ("m", "rad").
  static bool jogStepDuration(const link::Command& c, double max_duration, const char* unit,
                              double& duration, link::Reply& reply);

  // ---- the dead-man jog
  /// A jog command's common rules: velocity finite and within `limit`, refreshed only by the
  /// jog's owner and only while its dead-man has not expired (a refresh, kJogContinue, never
  /// starts a jog), started only when Enabled. False with the reason in `reply`; `starts` says
  /// whether it begins a new jog (the robot's machine then starts its generator and claims it).
  bool admitJog(int client, const link::Command& c, double limit, link::Reply& reply,
                bool& starts) const;
  /// Takes the jog's axis and velocity, valid for the dead-man timeout from `now_ns`.
  void takeJog(const link::Command& c, std::int64_t now_ns);
  /// The same at this cycle's time (a jog the machine drives itself, e.g. a switch search).
  void takeJog(const link::Command& c) { takeJog(c, now_ns_); }
  /// The jog velocity at `now_ns`: zero once the dead-man has expired.
  double jogVelocityAt(std::int64_t now_ns);

  // ---- motion, stops, faults
  void claimMotion(int client, std::uint64_t id, MotionKind kind);
  bool ownerAlive(std::int64_t now_ns) const;
  /// Client `client` of `generation` is still there and heartbeating: same generation, a
  /// process in the slot, a heartbeat within the watchdog timeout and not from the future.
  bool clientAlive(int client, std::uint32_t generation, std::int64_t now_ns) const;
  void finishMotion(std::uint32_t result);
  void startStop(bool disable_after, const char* why);
  static constexpr int kEstopWord = -1;         ///< engageEstop's slot for the header's word
  static constexpr int kEstopChain = -2;        ///< ... for the hardware chain
  static constexpr int kSegmentTruncated = -3;  ///< ... for the segment's file losing its pages
  /// E-stop from process `pid` through client slot `slot` (or one of the sources above):
  /// latched in E-STOP, a controlled stop if the drives are on, then drives off.
  void engageEstop(std::int32_t pid, int slot);
  void fault(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void enterState(MachineState next);
  /// An event for the log and the clients. Rate-limited per kind (its format): at most
  /// kEventsPerKind a second, the rest summed up once a second ("N more like it"), so that a
  /// flood (a client sending garbage) can neither fill the disk nor push older events out of
  /// the ring. Errors are limited the same way (a scribbler can make one every cycle); the
  /// e-stops and what else must never be dropped go through safetyEvent.
  void event(link::EventLevel level, std::uint32_t code, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  /// An event never limited: the e-stop and what it does.
  void safetyEvent(link::EventLevel level, const char* format, ...)
      __attribute__((format(printf, 3, 4)));
  std::uint32_t generationOf(int client) const;

  // ---- what a robot's machine reads of the common state, and the few things it sets
  double period() const { return period_; }
  /// s the motions advance in this cycle: the period, or the wall-clock time since the last
  /// cycle (at most kMaxAdvance: beyond, the watchdog and the following error have a say).
  double advance() const { return advance_; }
  std::uint64_t cycleCount() const { return cycle_; }
  /// The cycle's last step: the next one is counted.
  void countCycle() { ++cycle_; }
  MotionKind motion() const { return motion_; }
  bool drivesEnabled() const { return drives_enabled_; }
  /// The jog's axis and velocity as commanded (jogVelocityAt applies the dead-man).
  int jogAxis() const { return jog_axis_; }
  double commandedJogVelocity() const { return jog_velocity_; }
  /// The setpoint the controller tracks this cycle.
  const trajectory::CartesianSetpoint& setpoint() const { return setpoint_; }
  void setSetpoint(const trajectory::CartesianSetpoint& setpoint) { setpoint_ = setpoint; }
  /// At rest at `pose`, motion Hold: what a robot's hold() does besides its own records.
  void holdSetpoint(const planar::Pose& pose) {
    setpoint_ = {pose, planar::Pose::Zero(), planar::Pose::Zero()};
    motion_ = MotionKind::kHold;
  }
  /// The controller found where the robot is (false: not yet, or no pose explains it).
  bool initialised() const { return initialised_; }
  void setInitialised(bool initialised) { initialised_ = initialised; }
  /// The drives a fault about to be raised concerns (bit i: drive i + 1), for fault_drives.
  void setFaultDrives(std::uint32_t drives) { fault_drives_ = drives; }

 private:
  void onExcitationSeries(int client, const link::Command& c, link::Reply& reply);
  void onExciteCommand(int client, const link::Command& c, link::Reply& reply);

  /// The excitation series a client is sending, coordinate by coordinate (kExcitationSeries),
  /// for its kExcite: another client's series start it afresh.
  struct ExcitationUpload {
    int client = -1;
    std::uint32_t generation = 0;
    int harmonics = 0;
    std::uint32_t coordinates_sent = 0;  ///< bit c: coordinate c sent
    trajectory::FourierCoefficients a, b;
  } upload_;

  PendingCheck pending_check_;
  link::Segment& segment_;
  double period_;
  double advance_ = 0.0;  ///< see advance()
  static constexpr double kMaxAdvance = 0.1;
  double watchdog_timeout_;
  std::uint64_t cycle_ = 0;
  MachineState state_ = MachineState::kDisabled;
  MotionKind motion_ = MotionKind::kNone;
  char fault_text_[link::kTextSize] = {};
  std::uint32_t fault_drives_ = 0;  ///< bit i: the fault concerns drive i (set before fault())
  bool drives_enabled_ = false;
  bool initialised_ = false;
  trajectory::CartesianSetpoint setpoint_;
  trajectory::StopGenerator stop_;
  int owner_ = -1;
  int jog_axis_ = 0;
  double jog_velocity_ = 0.0;
  std::uint64_t motion_id_ = 0;
  std::uint32_t motion_result_ = 0;
  std::uint64_t motions_completed_ = 0;

  void drainCommands(std::int64_t now_ns);
  void flushReplies();
  /// The header's e-stop word: any change since the last cycle is an e-stop.
  void readEstopWord();
  /// The header's disable word: any change since the last cycle is a disable request.
  void readDisableWord();
  /// Leaves fault or e-stop for disabled (Reset's work once nothing stands in its way).
  void completeReset(int client);
  /// A Reset waiting on the amplifiers after their reset pulse: its reply once their faults
  /// clear, or a refusal naming the drive after kAmplifierResetWait.
  void advanceAmplifierReset();
  static constexpr std::int64_t kAmplifierResetWaitNs = 500'000'000;
  bool amplifier_reset_pending_ = false;
  int amplifier_reset_client_ = -1;
  std::uint32_t amplifier_reset_generation_ = 0;
  bool enable_reply_pending_ = false;
  int enable_reply_client_ = -1;
  std::uint32_t enable_reply_generation_ = 0;
  link::Reply enable_reply_{};
  std::int64_t amplifier_reset_deadline_ns_ = 0;
  link::Reply amplifier_reset_reply_{};
  /// The header as nacelle-rt wrote it; a scribbled one is restored and the robot stopped, so
  /// that clients can attach again and nothing moves on a segment in doubt.
  void checkHeader();
  /// Once a second: each channel table back as keepChannelTable() kept it, if a client wrote
  /// over it (the console's plots, recordings and comparison table bind through them).
  void checkChannelTable();
  /// How often checkHeader() restored the header: read by the process's log thread, which says
  /// so even when a scribbled event ring lost the event itself.
  std::atomic<std::uint64_t> header_repairs_{0};
  /// E-stops once for each repair the segment guard made of the file since the last cycle.
  void checkSegmentFile();
  /// The controlled stop itself (abandon the motion, ramp down from the setpoint).
  void beginStop(const char* why);
  /// Enable, disable, e-stop, reset, abort; false for any other command.
  bool executeCommon(int client, const link::Command& c, link::Reply& reply);
  /// A robot command to its handler.
  void dispatch(int client, const link::Command& c, std::int64_t now_ns, link::Reply& reply);
  /// Enable (or enable in limit recovery): the amplifiers' handshake begins.
  void onEnableCommand(int client, const link::Command& c, link::Reply& reply);
  void onCommissioningCommand(const link::Command& c, link::Reply& reply);
  void onHomeCommand(int client, const link::Command& c, link::Reply& reply);
  /// Moves, presets, comparisons and jog steps wait until the robot is homed.
  bool admitHomed(link::Reply& reply);
  /// Moves, presets and comparisons are refused in commissioning mode.
  bool admitOutsideCommissioning(link::Reply& reply);
  /// An enable that waits for its amplifiers is answered once it has ended: accepted when
  /// enabled, rejected with the reason (a ready that never came, an e-stop, a disable).
  void advanceEnableReply();
  /// Drives off at rest; a controlled stop first while moving.
  void onDisableCommand();
  /// Leaves fault or e-stop, pulsing the amplifiers' fault reset first if they report one.
  void onResetCommand(int client, link::Reply& reply);

  double jog_timeout_;
  std::int64_t jog_deadline_ns_ = 0;
  bool shutdown_ = false;
  double commissioning_ = 0.0;        ///< share in force, 0: out of the mode
  double commissioning_share_ = 0.1;  ///< the share the mode uses when entered
  std::int64_t stall_ns_ = 0;
  bool jog_expired_ = false;  ///< the dead-man stopped this jog: refreshes may not revive it
  char jog_end_[link::kTextSize] = "released";  ///< why the last jog ended, for its refreshes
  bool jog_limit_stop_ = false;                 ///< the stop under way is a jog's, ended at a limit
  bool disable_after_stop_ = false;
  bool reply_deferred_ = false;
  std::uint32_t owner_generation_ = 0;
  void publishEvent(link::EventLevel level, std::uint32_t code, const char* format, va_list args)
      __attribute__((format(printf, 4, 0)));
  /// Publishes the "N more like it" summaries of the window that ended, starts the next.
  void rollEventWindow();
  static constexpr int kEventsPerKind = 10;
  static constexpr int kEventKinds = 24;
  struct EventKind {
    const char* format = nullptr;
    int published = 0;  ///< in this window
    int suppressed = 0;
    link::Event last{};  ///< the last one suppressed
  };
  EventKind event_kinds_[kEventKinds]{};
  double event_window_end_ = 1.0;
  std::uint64_t estop_requests_seen_ = 0, disable_requests_seen_ = 0;
  /// The slot that started the latest motion, and each slot's latest motion and result.
  int motion_slot_ = -1;
  std::uint64_t motion_end_cycle_ = ~std::uint64_t{0};  ///< the cycle the latest motion ended
  link::SlotMotion slot_motions_[link::kClientSlots]{};
  struct QueuedReply {
    int client;
    link::Reply reply;
  };
  /// At most every client's commands of one cycle, and a move check's verdict.
  static constexpr int kMaxQueuedReplies = 4 * link::kClientSlots + 4;
  QueuedReply queued_[kMaxQueuedReplies]{};
  int queued_count_ = 0;
  std::uint32_t rt_flags_ = 0;
  int rt_priority_ = 0, rt_cpu_ = -1;
  std::int64_t first_cycle_ns_ = -1;
  struct HeaderCopy {
    std::uint64_t magic;
    std::uint32_t abi_version, layout_size;
    char robot_name[link::kRobotNameSize];
    std::int32_t host_pid;
    std::int64_t period_ns;
    std::int32_t rt_pid;
    std::uint32_t telemetry_slots;
  } header_;
  /// The telemetry's and the report's channel tables as declared (Segment::channels,
  /// Segment::report_channels).
  struct KeptTable {
    link::Channel channels[link::kMaxChannels] = {};
    std::uint32_t count = 0;
  };
  KeptTable kept_tables_[2];
  /// " (archi)": the robot's name for refusals, "" where the host named none (a test rig).
  char robot_tag_[link::kRobotNameSize + 4] = {};
  bool channels_kept_ = false;
  double channel_check_time_ = 1.0;  ///< time() of the next check
  std::uint64_t telemetry_count_ = 0, event_count_ = 0, status_sequence_ = 0;
  std::int32_t estop_pid_ = 0;
  std::int64_t estop_ns_ = 0;
  std::int64_t now_ns_ = 0;  ///< CLOCK_MONOTONIC of this cycle
  Clock clock_ = Clock::kCycles;
  std::int64_t previous_now_ns_ = -1;
  // The amplifiers' handshake.
  std::uint32_t all_amplifiers_ = 0xFu;
  const char* amplifier_noun_ = "drive";
  std::int64_t ready_timeout_ns_ = 200'000'000;
  std::uint32_t amplifiers_ready_ = 0xFu, amplifiers_faulted_ = 0;
  bool enabling_ = false;  ///< amplifier enables out, waiting for every ready
  std::int64_t enable_deadline_ns_ = 0;
  bool estop_chain_open_ = false;
  int estop_slot_ = -1;
  bool orphaned_ = false;
  bool needs_homing_ = false, homed_ = true;
  link::HomingMethod homing_method_ = link::HomingMethod::kAbsolute;
  std::uint32_t switch_min_open_ = 0, switch_max_open_ = 0;
  link::EstopSource estop_source_ = link::EstopSource::kNone;
  /// The segment guard's handle (-1: none) and the repairs of the file it had made when the
  /// cycle last looked.
  int segment_guard_ = -1;
  std::uint64_t segment_repairs_seen_ = 0;
  link::Event event_{};
  link::Reply reply_{};
};

}  // namespace nacelle::machine
