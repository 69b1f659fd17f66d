// SPDX-License-Identifier: GPL-3.0-or-later
#include "machine/dextar_machine.hpp"

#include "trajectory/five_bar_move_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

#include <Eigen/LU>

#include "link/link_names.hpp"
#include "link/link_text.hpp"
#include "telemetry/dextar_channels.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "units/angles.hpp"

namespace nacelle::machine {
namespace {

using five_bar::Joints;
using five_bar::Point;
using link::Command;
using link::CommandType;
using link::RejectReason;
using link::Reply;

/// Samples of a move checked before it starts: ~0.4 µs each, inside one 1 ms cycle.
constexpr int kCheckSamples = 200;
/// Instants of a check evaluated per cycle: about 20 µs of the 1 ms period on this machine
/// (a move's ~420, over some 14 cycles; an excitation's 257, over 9), where the whole check in
/// one cycle took 107 µs (237 µs an excitation's).
constexpr int kCheckSlice = 32;

planar::Pose pose(const Point& c) {
  return {c.x(), c.y(), 0.0};
}

Point point(const planar::Pose& p) {
  return p.head<2>();
}

}  // namespace

DextarMachine::DextarMachine(const config::DextarConfig& config,
                             const DextarMachineSettings& settings, link::Segment& segment,
                             drives::MotorInterface& motors)
    : MachineBase(segment, 1.0 / config.control.rate, settings.watchdog_timeout,
                  settings.jog_timeout,
                  planar::Pose(settings.stop_deceleration, settings.stop_deceleration, 1.0)),
      config_(config),
      settings_(settings),
      motors_(motors),
      controller_(config.model, config.control),
      crossing_(trajectory::CrossingTrajectory::paper(
          five_bar::FiveBarKinematics(config.model).axisSingularPoint())),
      jog_(planar::Pose(settings.jog_acceleration, settings.jog_acceleration, 1.0)) {
  setAmplifiers(drives::kAllMotors, "motor", settings.amplifier_ready_timeout);
  telemetry::ChannelDeclaration declaration(segment.channels);
  channelsOf(declaration, std::as_const(record_));
  declaration.publish();
  keepChannelTable();
  // The crossing is checked once here, outside the RT loop: reach and Type 1 everywhere, the
  // torque the general model asks outside the singular zone.
  crossing_ok_ = crossing_.monotonic();
  if (!crossing_ok_) std::snprintf(crossing_problem_, sizeof crossing_problem_, "not monotonic");
  const five_bar::FiveBarKinematics& k = controller_.kinematics();
  for (int n = 0; n <= 800 && crossing_ok_; ++n) {
    const trajectory::PathPoint p = crossing_.at(crossing_.duration() * n / 800.0);
    Joints q;
    if (!k.inverse(p.position, q) || k.type1Measure(p.position, q) < settings_.type1_margin) {
      crossing_ok_ = false;
      std::snprintf(crossing_problem_, sizeof crossing_problem_,
                    "(%.3f, %.3f) m is out of reach or near a Type 1 singularity", p.position.x(),
                    p.position.y());
    }
  }
}

// ---- the cycle --------------------------------------------------------------------------

void DextarMachine::readDrives(std::int64_t now_ns) {
  drives::MotorReadout& readout = readout_;
  readout = motors_.read();
  const bool finite = keepFinite(readout.position.data(), last_position_.data(), 2, "angle");
  superviseAmplifiers(readout.ready, readout.faulted, now_ns);
  superviseLimitSwitches(readout.limit_min_open, readout.limit_max_open);
  if (switch_recovery_ && (limitSwitchesOpen() == 0 || drivesOff())) {
    if (!drivesOff())
      event(link::EventLevel::kInfo, 0, "every limit switch closed: limit recovery ended");
    switch_recovery_ = false;
  }
  const five_bar::Joints previous_raw = raw_position_;
  raw_position_ = readout.position;
  // Incremental encoders read from wherever they powered up: until homed, the robot is taken
  // to rest at its reference point, so that jogs have a pose to work from.
  if (!homed() && !provisional_home_ && finite) {
    const std::vector<double>& r = config_.hardware.reference_pose;
    five_bar::Joints at_reference;
    if (controller_.kinematics().inverse(five_bar::Point(r[0], r[1]), at_reference))
      home_offset_ = at_reference - raw_position_;
    provisional_home_ = true;
  }
  if (switch_homing_.active) advanceSwitchHoming(readout, previous_raw, now_ns);
  readout.position += home_offset_;
  // The simulation's platform at the same instant as the encoders (write() steps the plant).
  truth_known_ = motors_.truePlatform(truth_);
  if (!initialised() && finite) {
    // The encoders cannot tell the assembly modes apart: at start the platform is taken in the
    // crossing's start mode (+1, which --home enforces); after a reset, in the mode tracked
    // until then, so that a fault between the two crossings does not flip the estimate to the
    // mirror point of the same motor angles.
    setInitialised(controller_.reset(readout.position, restart_mode_));
    hold_point_ = controller_.output().estimate;
    setSetpoint({pose(hold_point_), planar::Pose::Zero(), planar::Pose::Zero()});
    if (!initialised()) fault("the motor angles have no platform position (|BD| > 2l)");
  }
  // Homed on the switches in this cycle: the final move starts from the new estimate at once,
  // so that whoever waits for the homing sees it homed only with the move under way.
  if (final_move_pending_ && initialised()) startFinalMove();
}

void DextarMachine::prepareSetpoint(std::int64_t now_ns) {
  advanceCheck(now_ns);
}

void DextarMachine::control() {
  const control::FiveBarControlOutput& out = controller_.step(
      readout_.position, control::FiveBarDesired{point(setpoint().pose), point(setpoint().velocity),
                                                 point(setpoint().acceleration)});
  if (!readout_.ok) fault("the motors report a fault");
  if (drivesEnabled()) supervise(readout_, out);
  // Commissioning mode caps what reaches the amplifiers, whatever the controller asks.
  applied_ = commissioned(out.applied, controller_.settings().torque_limit);
  // A switch search pushes gently: at most a fifth of the torque limit, whatever it meets.
  if (switch_homing_.active) {
    const double cap = 0.2 * controller_.settings().torque_limit;
    for (int i = 0; i < 2; ++i) applied_[i] = std::clamp(applied_[i], -cap, cap);
  }
  valid_ = out.valid;
}

void DextarMachine::writeDrives() {
  motors_.write(applied_, drivesEnabled() && valid_);
}

// ---- commands ---------------------------------------------------------------------------

double DextarMachine::zone() const {
  const control::FiveBarControlSettings& s = controller_.settings();
  return settings_.singular_zone_factor * s.alpha * s.epsilon;
}

double DextarMachine::minDeltaFrom(const Point& c) const {
  return trajectory::fiveBarMinDelta(controller_.kinematics(), c, zone());
}

bool DextarMachine::poseAllowed(const Point& c, double min_delta, char* why,
                                std::size_t size) const {
  return trajectory::fiveBarPoseAllowed(controller_.kinematics(), c, min_delta,
                                        controller_.output().assembly_mode, settings_.type1_margin,
                                        why, size);
}

trajectory::FiveBarCheckLimits DextarMachine::checkLimits() const {
  trajectory::FiveBarCheckLimits limits;
  limits.type1_margin = settings_.type1_margin;
  limits.zone = zone();
  limits.samples = kCheckSamples;
  return limits;
}

void DextarMachine::beginCheck(int client, std::uint64_t id, const Piece* plan, int count) {
  for (int i = 0; i < count; ++i) pending_plan_[i] = plan[i];
  pending_count_ = count;
  pending_is_excitation_ = false;
  beginPendingCheck(client, id, pose(hold_point_), true);
  if (!checkNextPiece(0)) checker_ = trajectory::FiveBarMoveChecker();  // nothing to check
}

bool DextarMachine::checkNextPiece(int from) {
  for (pending_piece_ = from; pending_piece_ < pending_count_; ++pending_piece_)
    if (!pending_plan_[pending_piece_].crossing) {
      checker_.start(controller_, pending_plan_[pending_piece_].move,
                     controller_.output().assembly_mode, checkLimits());
      return true;
    }
  return false;
}

void DextarMachine::beginExcitationCheck(int client, std::uint64_t id,
                                         const trajectory::FiveBarExcitation& excitation) {
  pending_excitation_ = excitation;
  pending_is_excitation_ = true;
  pending_count_ = 0;
  beginPendingCheck(client, id, pose(hold_point_), true);
  // 90 % of the supervisor's speed trip, as a move may use 90 % of the torque limit: the rest
  // for the feedback loop.
  checker_.start(controller_, pending_excitation_, controller_.output().assembly_mode,
                 checkLimits(), 0.9 * settings_.motor_speed_trip);
}

void DextarMachine::advanceCheck(std::int64_t now_ns) {
  if (!pendingCheckGoesOn(now_ns)) return;
  if (!checker_.advance(kCheckSlice)) return;
  const trajectory::FiveBarMoveChecker::Verdict& verdict = checker_.verdict();
  if (verdict.ok() && !pending_is_excitation_ && checkNextPiece(pending_piece_ + 1)) return;
  Reply reply = checkedReply(pose(hold_point_));
  const int client = pendingCheck().client;
  const std::uint64_t id = pendingCheck().id;
  if (!verdict.ok()) {
    reject(reply,
           verdict.fault == trajectory::FiveBarMoveFault::kPose ? RejectReason::kUnreachable
                                                                : RejectReason::kLimit,
           "%sat t = %.3f s: %s", pending_is_excitation_ ? "excitation " : "", verdict.fail_time,
           verdict.why);
  } else if (reply.status != link::ReplyStatus::kAccepted) {
    // the machine changed while it was checked: said in the reply
  } else if (pending_is_excitation_) {
    excitation_ = pending_excitation_;
    plan_count_ = 0;
    startMotion(client, id, MotionKind::kTrajectory);
    excitation_running_ = true;
    excitationStarted(excitation_);
  } else {
    for (int i = 0; i < pending_count_; ++i) plan_[i] = pending_plan_[i];
    plan_count_ = pending_count_;
    startMotion(client, id, MotionKind::kTrajectory);
  }
  answerPendingCheck(reply);
}

void DextarMachine::onStateChange(MachineState next) {
  if (next != MachineState::kMoving) cancelPendingCheck(link::stateName(next).data());
}

void DextarMachine::onExcite(int client, const Command& c, const trajectory::FourierCoefficients& a,
                             const trajectory::FourierCoefficients& b, Reply& reply) {
  if (c.pose[2] != 0.0)
    return reject(reply, RejectReason::kOutOfRange,
                  "DexTAR has no orientation: theta must be 0, got %.4f", c.pose[2]);
  const Point start(c.pose[0], c.pose[1]);
  if ((start - hold_point_).norm() > 1e-4)
    return reject(reply, RejectReason::kBadState,
                  "the robot is at (%.4f, %.4f), not at the excitation's start (%.4f, %.4f): move "
                  "there first",
                  hold_point_.x(), hold_point_.y(), start.x(), start.y());
  trajectory::FiveBarExcitation e;
  e.start = hold_point_;
  e.period = c.duration;
  e.periods = c.count;
  e.a = a;
  e.b = b;
  beginExcitationCheck(client, c.id, e);
}

void DextarMachine::startMotion(int client, std::uint64_t id, MotionKind kind) {
  excitation_running_ = false;
  plan_index_ = 0;
  plan_time_ = 0.0;
  claimMotion(client, id, kind);
}

bool DextarMachine::moving() const {
  return state() == MachineState::kMoving || state() == MachineState::kStopping;
}

void DextarMachine::onJog(int client, const Command& c, std::int64_t now_ns, Reply& reply) {
  if (c.axis != 0 && c.axis != 1 && c.axis != 3 && c.axis != 4)
    return reject(reply, RejectReason::kOutOfRange,
                  "jog axis %d: DexTAR jogs 0-1 (x, y) or 3-4 (motors 1-2)", c.axis);
  if (!homed() && c.axis < 3)
    return reject(reply, RejectReason::kBadState,
                  "not homed: motor jogs only (axes 3-4), then home at the reference point");
  if (switch_recovery_) {
    // Away from the open switch, in motor space, slowly: a Cartesian jog moves both motors.
    if (c.axis < 3)
      return reject(reply, RejectReason::kLimit,
                    "a limit switch is open: only motor jogs (axes 3-4) away from it");
    double velocity[2] = {0.0, 0.0};
    velocity[c.axis - 3] = c.velocity;
    char why[link::kTextSize];
    if (headsIntoOpenSwitch(velocity, 2, why, sizeof why))
      return reject(reply, RejectReason::kLimit, "%s", why);
  }
  const double limit =
      commissionedSpeed(c.axis < 3 ? settings_.jog_max_speed : settings_.motor_jog_max_speed) *
      (switch_recovery_ || !homed() ? 0.1 : 1.0);
  // Commissioning mode clamps a faster jog to its speed (the console's default would be
  // refused otherwise), and the reply says so.
  link::Command jog = c;
  const bool clamped = (commissioning() > 0.0 || switch_recovery_ || !homed()) &&
                       std::isfinite(jog.velocity) && std::abs(jog.velocity) > limit;
  if (clamped) jog.velocity = std::copysign(limit, jog.velocity);
  bool starts = false;
  if (!admitJog(client, jog, limit, reply, starts)) return;
  if (starts) {
    // Refuse at once a jog that could not stop before leaving the allowed region.
    const Point v = jogVelocity(jog.axis, jog.velocity, hold_point_);
    if (v.norm() > 0.0) {
      char why[link::kTextSize];
      const Point reach = v * (v.norm() / (2.0 * settings_.jog_acceleration)) + 1e-3 * v / v.norm();
      if (!poseAllowed(hold_point_ + reach, minDeltaFrom(hold_point_), why, sizeof why))
        return reject(reply, RejectReason::kUnreachable, "jog refused: %s", why);
    }
    jog_min_delta_ = minDeltaFrom(hold_point_);
    jog_.start(pose(hold_point_));
    startMotion(client, c.id, MotionKind::kJog);
  }
  takeJog(jog, now_ns);
  if (clamped)
    link::formatText(reply.text, sizeof reply.text, "%s: jog speed clamped to %.3f %s",
                     switch_recovery_ ? "limit recovery"
                     : !homed()       ? "not homed"
                                      : "commissioning",
                     limit, c.axis < 3 ? "m/s" : "rad/s");
}

bool DextarMachine::homeAt(const double* pose, char* why, std::size_t size) {
  const five_bar::Point at(pose[0], pose[1]);
  five_bar::Joints q;
  if (!poseAllowed(at, 0.0, why, size)) return false;
  if (!controller_.kinematics().inverse(at, q)) {
    std::snprintf(why, size, "(%.4f, %.4f) m is out of DexTAR's reach", at.x(), at.y());
    return false;
  }
  const five_bar::Joints change = q - raw_position_ - home_offset_;
  home_offset_ = q - raw_position_;
  std::snprintf(why, size, "at (%.4f, %.4f), motor offsets moved by %.2f, %.2f deg", at.x(), at.y(),
                change[0] * 180.0 / std::numbers::pi, change[1] * 180.0 / std::numbers::pi);
  return true;
}

bool DextarMachine::canEnable(bool recovery, Reply& reply) {
  if (!switchesAllowEnable(recovery, reply)) return false;
  switch_recovery_ = limitSwitchesOpen() != 0;
  if (switch_recovery_)
    event(link::EventLevel::kWarning, 0,
          "enabled in LIMIT RECOVERY (a limit switch is open): slow motor jogs away from it only");
  return true;
}

bool DextarMachine::admitMove(Reply& reply) {
  if (switch_recovery_) {
    reject(reply, RejectReason::kBadState,
           "limit recovery: only motor jogs away from the open limit switch");
    return false;
  }
  if (!noCheckPending(reply)) return false;
  if (state() == MachineState::kEnabled) return true;
  reject(reply, RejectReason::kBadState, "cannot start a move while %s",
         link::stateName(state()).data());
  return false;
}

void DextarMachine::startMove(int client, std::uint64_t id, const Point& goal,
                              trajectory::ProfileKind profile, double duration) {
  const trajectory::CartesianMove move(pose(hold_point_), pose(goal),
                                       trajectory::MotionProfile(profile, duration));
  const Piece plan[1] = {Piece{false, 0.0, move}};
  beginCheck(client, id, plan, 1);
}

void DextarMachine::onJogStep(int client, const Command& c, Reply& reply) {
  if (c.axis != 0 && c.axis != 1)
    return reject(reply, RejectReason::kOutOfRange, "jog step axis %d: DexTAR steps 0-1 (x, y)",
                  c.axis);
  if (!std::isfinite(c.step) || !std::isfinite(c.velocity))
    return reject(reply, RejectReason::kNotFinite, "jog step or velocity is not finite");
  const double speed = std::abs(c.velocity);
  const double top = commissionedSpeed(settings_.jog_max_speed);
  if (!(speed > 0.0) || speed > top || std::abs(c.step) > 0.1)
    return reject(reply, RejectReason::kOutOfRange,
                  "jog step %.4f m at %.3f m/s: speed in (0, %.2f], step within 0.1 m", c.step,
                  c.velocity, top);
  Point goal = hold_point_;
  goal[c.axis] += c.step;
  double duration = 0.0;
  if (!jogStepDuration(c, settings_.max_move_duration, "m", duration, reply)) return;
  startMove(client, c.id, goal, trajectory::ProfileKind::kQuintic, duration);
}

void DextarMachine::onMoveTo(int client, const Command& c, Reply& reply) {
  if (!moveTimingOk(c, settings_.min_move_duration, settings_.max_move_duration, reply)) return;
  if (c.pose[2] != 0.0)
    return reject(reply, RejectReason::kOutOfRange,
                  "DexTAR has no orientation: theta must be 0, got %.4f", c.pose[2]);
  startMove(client, c.id, Point(c.pose[0], c.pose[1]),
            static_cast<trajectory::ProfileKind>(c.profile), c.duration);
}

void DextarMachine::onRunPreset(int client, const Command& c, std::string_view name, Reply& reply) {
  if (name != "dextar-crossing")
    return reject(reply, RejectReason::kOutOfRange, "preset '%.*s': DexTAR has dextar-crossing",
                  static_cast<int>(name.size()), name.data());
  if (!crossing_ok_)
    return reject(reply, RejectReason::kUnreachable, "the crossing is not feasible: %s",
                  crossing_problem_);
  // From assembly mode +1 the paper's round trip P0 → Pf → P0 (two crossings); from −1
  // (after a stop between them) its second half, Pf → P0 (one crossing back).
  const bool round_trip = controller_.output().assembly_mode > 0;
  const double from = round_trip ? 0.0 : 0.5 * crossing_.duration();
  Piece plan[2];
  int count = 0;
  const Point start = crossing_.at(from).position;
  if ((start - hold_point_).norm() > 1e-4) {
    const double approach =
        std::max(0.2, trajectory::kQuinticPeakToMeanSpeed * (start - hold_point_).norm() /
                          settings_.approach_speed);
    const trajectory::CartesianMove move(
        pose(hold_point_), pose(start),
        trajectory::MotionProfile(trajectory::ProfileKind::kQuintic, approach));
    plan[count++] = Piece{false, 0.0, move};
  }
  plan[count++] = Piece{true, from, trajectory::CartesianMove()};
  (void)reply;  // answered once the approach is checked
  beginCheck(client, c.id, plan, count);
}

void DextarMachine::onSetGains(const Command& c, Reply& reply) {
  if (!admitGains(c, settings_.min_natural_frequency, settings_.max_natural_frequency,
                  settings_.min_damping_ratio, settings_.max_damping_ratio, config_.control.rate,
                  moving(), reply))
    return;
  controller_.setGains(c.gains[0], c.gains[1]);
}

void DextarMachine::onSetSettings(const Command& c, Reply& reply) {
  const double* eta1 = link::settingIn(c, "eta1");
  const double* eta2 = link::settingIn(c, "eta2");
  const double* epsilon = link::settingIn(c, "epsilon");
  const double* alpha = link::settingIn(c, "alpha");
  if (moving())
    return reject(reply, RejectReason::kBadState,
                  "the overconstraint and the blend change only while not moving");
  // Checked together first: a command that changes both pairs applies both or neither.
  const Joints eta = controller_.overconstraint();
  const Joints new_eta(eta1 ? *eta1 : eta[0], eta2 ? *eta2 : eta[1]);
  if (std::abs(new_eta[0]) > settings_.max_eta || std::abs(new_eta[1]) > settings_.max_eta)
    return reject(reply, RejectReason::kOutOfRange, "eta (%.2f, %.2f) N*m beyond +-%.1f N*m",
                  new_eta[0], new_eta[1], settings_.max_eta);
  const double new_epsilon = epsilon ? *epsilon : controller_.settings().epsilon;
  const double new_alpha = alpha ? *alpha : controller_.settings().alpha;
  if ((epsilon || alpha) &&
      !(new_epsilon > 0.0 && new_epsilon < 1.0 && new_alpha > 1.0 && new_epsilon * new_alpha < 1.0))
    return reject(reply, RejectReason::kOutOfRange,
                  "epsilon %.3f, alpha %.2f: expected 0 < epsilon < 1, alpha > 1, "
                  "alpha * epsilon < 1",
                  new_epsilon, new_alpha);
  if (epsilon || alpha) {
    if (!controller_.setBlend(new_epsilon, new_alpha))
      return reject(reply, RejectReason::kOutOfRange,
                    "epsilon %.3f, alpha %.2f: refused by the controller", new_epsilon, new_alpha);
  }
  if (eta1 || eta2) {
    controller_.setOverconstraint(new_eta);
    event(link::EventLevel::kInfo, 0, "overconstraint eta = (%.2f, %.2f) N*m", new_eta[0],
          new_eta[1]);
  }
}

// ---- motion -----------------------------------------------------------------------------

Point DextarMachine::jogVelocity(int axis, double velocity, const Point& at) const {
  if (axis < 2) return axis == 0 ? Point(velocity, 0.0) : Point(0.0, velocity);
  // A motor alone: the end-effector velocity that turns motor i at the asked speed and holds
  // the other, ẋ = J_inv⁻¹ q̇ (jogs stay out of the singular zone, where J_inv is invertible),
  // capped at the Cartesian jog speed.
  const five_bar::FiveBarKinematics& k = controller_.kinematics();
  Joints q;
  if (!k.inverse(at, q)) return Point::Zero();
  Joints motor = Joints::Zero();
  motor[axis - 3] = velocity;
  const Point v = k.jacobians(at, q).j_inv.partialPivLu().solve(motor);
  const double n = v.norm();
  return n > settings_.jog_max_speed ? Point(v * (settings_.jog_max_speed / n)) : v;
}

void DextarMachine::hold(const planar::Pose& at) {
  hold_point_ = point(at);
  holdSetpoint(pose(hold_point_));
  plan_count_ = 0;
  excitation_running_ = false;
}

planar::Pose DextarMachine::estimatePose() const {
  return pose(controller_.output().estimate);
}

void DextarMachine::onReset() {
  saturated_cycles_ = 0;
  restart_mode_ = controller_.output().assembly_mode;
}

void DextarMachine::onAbandon(const char* why) {
  plan_count_ = 0;
  excitation_running_ = false;
  if (switch_homing_.active)
    event(link::EventLevel::kWarning, 0, "switch homing abandoned (%s): not homed", why);
  switch_homing_.active = false;
}

bool DextarMachine::startSwitchHoming(int client, std::uint64_t id, Reply& reply) {
  if (!config_.hardware.switch_homing) {
    reject(reply, RejectReason::kUnsupported,
           "hardware.homing is not switches: home by reference pose (home --pose X,Y)");
    return false;
  }
  if (!admitMove(reply)) return false;
  switch_homing_ = SwitchHoming{};
  switch_homing_.active = true;
  switch_homing_.start = raw_position_[0];
  switch_homing_.client = client;
  switch_homing_.id = id;
  final_move_pending_ = false;
  jog_.start(pose(hold_point_));
  startMotion(client, id, MotionKind::kJog);
  // The search's first jog in this cycle already: the dead-man waits for no one else.
  link::Command search{};
  search.axis = 3;
  search.velocity = config_.hardware.home_search_velocity[0];
  takeJog(search);
  event(link::EventLevel::kInfo, 0, "switch homing: motor 1 searching for its switch");
  return true;
}

void DextarMachine::latched(int m, std::int64_t now_ns) {
  SwitchHoming& h = switch_homing_;
  if (m == 0) {
    h.motor = 1;
    h.start = raw_position_[1];
    event(link::EventLevel::kInfo, 0, "switch homing: motor 2 searching for its switch");
    return;
  }
  // Both latched: the offsets apply once the jog has come to rest.
  h.finishing = true;
  link::Command stop{};
  stop.axis = 3 + m;
  takeJog(stop, now_ns);
}

void DextarMachine::advanceSwitchHoming(const drives::MotorReadout& readout,
                                        const five_bar::Joints& previous_raw, std::int64_t now_ns) {
  SwitchHoming& h = switch_homing_;
  if (h.finishing) {
    // At rest again: the offsets apply, and the estimate starts afresh from them in this cycle
    // (never under a running jog, whose setpoint would jump).
    if (motion() == MotionKind::kJog) return;
    for (int i = 0; i < 2; ++i)
      home_offset_[i] =
          config_.hardware.home_switch_position[static_cast<std::size_t>(i)] - h.latch[i];
    h.active = false;
    markHomed(config_.hardware.home_use_index ? "on the switches and index pulses"
                                              : "on the switches");
    final_move_pending_ = config_.hardware.home_final_move;
    return;
  }
  const int m = h.motor;
  const double search = config_.hardware.home_search_velocity[static_cast<std::size_t>(m)];
  if (h.awaiting_index) {
    if ((readout.index_fired & (1u << m)) != 0) {
      // The count restarted at the index: the offset takes the jump, so the controller sees the
      // motor where it was (less the motion of part of a period at the latch speed), and the
      // index's own reading in the new count is the latch.
      home_offset_[m] += previous_raw[m] - raw_position_[m];
      h.latch[m] = readout.index_position[m];
      h.awaiting_index = false;
      latched(m, now_ns);
      if (h.finishing) return;
    } else if (std::abs(raw_position_[m] - h.index_start) > 2.0 * std::numbers::pi) {
      h.active = false;
      fault("motor %d: no index pulse within a turn after its home switch", m + 1);
      return;
    }
  } else {
    const bool on = (readout.home_switch & (1u << m)) != 0;
    // A search that turns further than a whole turn has missed its switch.
    if (!h.latching && std::abs(raw_position_[m] - h.start) > 2.0 * std::numbers::pi) {
      h.active = false;
      fault("motor %d: its home switch not found within a turn", m + 1);
      return;
    }
    if (!h.latching && on) h.latching = true;
    if (h.latching && !on) {
      h.latching = false;
      if (config_.hardware.home_use_index) {
        if (!motors_.armIndex(m)) {
          h.active = false;
          fault("motor %d: hardware.home_use_index, but no index-enable wired to it", m + 1);
          return;
        }
        h.awaiting_index = true;
        h.index_start = raw_position_[m];
      } else {
        h.latch[m] = raw_position_[m];
        latched(m, now_ns);
        if (h.finishing) return;
      }
    }
  }
  // Towards the switch at the search speed, back off it (and on to the index) at a tenth of it.
  const double velocity = config_.hardware.home_search_velocity[static_cast<std::size_t>(h.motor)];
  link::Command jog{};
  jog.axis = 3 + h.motor;
  jog.velocity = h.latching || h.awaiting_index ? -0.1 * search : velocity;
  takeJog(jog, now_ns);  // the machine's own refresh: the owner's heartbeat still rules
}

void DextarMachine::startFinalMove() {
  final_move_pending_ = false;
  const std::vector<double>& r = config_.hardware.reference_pose;
  const Point goal(r[0], r[1]);
  const double distance = (goal - hold_point_).norm();
  if (distance < 1e-5) return;
  // A quintic's peak speed is 1.875 times its mean: at half the (commissioned) jog speed.
  const double speed = 0.5 * commissionedSpeed(settings_.jog_max_speed);
  const double duration = std::clamp(1.875 * distance / speed, settings_.min_move_duration,
                                     settings_.max_move_duration);
  // Checked whole in this cycle, not a slice per cycle as a client's moves are: whoever waits
  // for the homing must see it homed only with the move under way. Once a homing, at rest.
  const trajectory::CartesianMove move(
      pose(hold_point_), pose(goal),
      trajectory::MotionProfile(trajectory::ProfileKind::kQuintic, duration));
  char why[link::kTextSize];
  double t = 0.0;
  if (trajectory::checkFiveBarMove(controller_, move, controller_.output().assembly_mode,
                                   checkLimits(), why, sizeof why,
                                   &t) != trajectory::FiveBarMoveFault::kNone) {
    event(link::EventLevel::kWarning, 0,
          "switch homing: no final move to (%.4f, %.4f) m: at t = %.3f s: %s", goal.x(), goal.y(),
          t, why);
    return;
  }
  plan_[0] = Piece{false, 0.0, move};
  plan_count_ = 1;
  startMotion(switch_homing_.client, switch_homing_.id, MotionKind::kTrajectory);
  event(link::EventLevel::kInfo, 0, "switch homing: final move to (%.4f, %.4f) m in %.1f s",
        goal.x(), goal.y(), duration);
}

trajectory::CartesianSetpoint DextarMachine::nextSetpoint(std::int64_t now_ns) {
  switch (motion()) {
    case MotionKind::kNone:
      return {pose(controller_.output().estimate), planar::Pose::Zero(), planar::Pose::Zero()};
    case MotionKind::kHold:
      return {pose(hold_point_), planar::Pose::Zero(), planar::Pose::Zero()};
    case MotionKind::kTrajectory: {
      plan_time_ += advance();
      if (excitation_running_) {
        if (plan_time_ < excitation_.duration()) {
          const control::FiveBarDesired d = excitation_.at(plan_time_);
          return {pose(d.position), pose(d.velocity), pose(d.acceleration)};
        }
        return completeMotion(pose(excitation_.start));
      }
      const Piece& piece = plan_[plan_index_];
      const double duration =
          piece.crossing ? crossing_.duration() - piece.crossing_from : piece.move.duration();
      if (plan_time_ < duration) {
        if (!piece.crossing) return piece.move.at(plan_time_);
        const trajectory::PathPoint p = crossing_.at(piece.crossing_from + plan_time_);
        return {pose(p.position), pose(p.velocity), pose(p.acceleration)};
      }
      if (plan_index_ + 1 < plan_count_) {
        ++plan_index_;
        plan_time_ = 0.0;
        return nextSetpoint(now_ns);
      }
      return completeMotion(piece.crossing ? pose(crossing_.at(crossing_.duration()).position)
                                           : piece.move.to());
    }
    case MotionKind::kJog: {
      jogVelocityAt(now_ns);
      planar::Pose target = planar::Pose::Zero();
      target.head<2>() = jogVelocity(jogAxis(), commandedJogVelocity(), point(setpoint().pose));
      jog_.setTargetVelocity(target);
      const trajectory::CartesianSetpoint& next = jog_.step(advance());
      // Refuse to go where the robot could not stop in time: check the stopping point.
      Point stopping = point(next.pose);
      const double speed = next.velocity.head<2>().norm();
      stopping += next.velocity.head<2>() * speed / (2.0 * settings_.jog_acceleration);
      char why[link::kTextSize];
      if (!poseAllowed(stopping, jog_min_delta_, why, sizeof why)) return stopJogAtLimit(next, why);
      if (commandedJogVelocity() == 0.0 && jog_.atRest()) return completeMotion(next.pose);
      return next;
    }
    case MotionKind::kStop:
      return stepStop();
  }
  return setpoint();
}

// ---- safety -----------------------------------------------------------------------------

void DextarMachine::supervise(const drives::MotorReadout& readout,
                              const control::FiveBarControlOutput& out) {
  if (!readout.position.allFinite()) return fault("non-finite motor angles");
  if (!out.valid) return fault("controller output not finite (no platform position)");
  const five_bar::FiveBarKinematics& k = controller_.kinematics();
  if (k.type1Measure(out.estimate, readout.position) < 0.5 * settings_.type1_margin)
    return fault("near a Type 1 (leg) singularity");
  for (int i = 0; i < 2; ++i)
    if (std::abs(out.velocity[i]) > settings_.motor_speed_trip)
      return fault("motor %d at %.1f rad/s beyond %.0f rad/s", i + 1, out.velocity[i],
                   settings_.motor_speed_trip);
  saturated_cycles_ = out.saturated ? saturated_cycles_ + 1 : 0;
  if (saturated_cycles_ * period() > settings_.saturation_trip_time)
    return fault("motor torques saturated for over %.0f ms", 1e3 * settings_.saturation_trip_time);
  const double error = out.error.cwiseAbs().maxCoeff();
  if (error > settings_.following_error_trip)
    return fault("joint following error %.2f deg beyond %.2f deg", units::degrees(error),
                 units::degrees(settings_.following_error_trip));
}

// ---- records ----------------------------------------------------------------------------

void DextarMachine::publish(std::int64_t now_ns, const CycleTiming& timing) {
  const drives::MotorReadout& readout = readout_;
  const control::FiveBarControlOutput& out = controller_.output();
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * 100.0 * period());
  acceleration_estimate_ +=
      alpha * ((out.estimate_velocity - previous_velocity_) / period() - acceleration_estimate_);
  previous_velocity_ = out.estimate_velocity;

  telemetry::DextarRecord& r = record_;
  for (int i = 0; i < 2; ++i) {
    r.q[i] = readout.position[i];
    r.q_dot[i] = out.velocity[i];
    r.x_desired[i] = setpoint().pose[i];
    r.x_dot_desired[i] = setpoint().velocity[i];
    r.x[i] = out.estimate[i];
    r.error[i] = setpoint().pose[i] - out.estimate[i];
    r.x_dot[i] = out.estimate_velocity[i];
    r.x_ddot[i] = acceleration_estimate_[i];
    r.applied[i] = drivesEnabled() ? applied_[i] : 0.0;
    r.torque[i] = out.torque[i];
    r.eta[i] = controller_.overconstraint()[i];
    r.q_desired[i] = out.q_desired[i];
    r.joint_error[i] = out.error[i];
  }
  r.delta = out.delta;
  r.sigma = out.sigma;
  r.assembly_mode = out.assembly_mode;
  r.epsilon = controller_.settings().epsilon;
  r.alpha = controller_.settings().alpha;
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  r.x_true[0] = truth_known_ ? truth_.x() : kUnknown;
  r.x_true[1] = truth_known_ ? truth_.y() : kUnknown;

  link::TelemetrySample& s = sample_;
  fillTelemetry(s, timing);
  s.excitation_period =
      excitationPeriod(excitation_running_, plan_time_, excitation_.period, excitation_.periods);
  telemetry::ChannelValues values(s.channels);
  channelsOf(values, std::as_const(r));
  publishTelemetry(s);

  link::Status& st = status_;
  fillStatus(st, now_ns, timing);
  st.pose[0] = out.estimate.x();
  st.pose[1] = out.estimate.y();
  st.pose[2] = 0.0;
  st.natural_frequency = controller_.settings().natural_frequency;
  st.drive_limit = controller_.settings().torque_limit;
  st.recovery = switch_recovery_ ? 1u : 0u;
  st.damping_ratio = controller_.settings().damping_ratio;
  writeStatus(st);
}

}  // namespace nacelle::machine
