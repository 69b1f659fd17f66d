// SPDX-License-Identifier: GPL-3.0-or-later
#include "machine/archi_machine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

#include "link/link_names.hpp"
#include "link/link_text.hpp"
#include "telemetry/archi_channels.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "trajectory/archi_paper_move.hpp"
#include "units/angles.hpp"

namespace nacelle::machine {
namespace {

using link::Command;
using link::CommandType;
using link::RejectReason;
using link::Reply;

/// Move samples checked per cycle: ~6 µs, so a 400 ms move is checked in 25 ms without the
/// cycle overrunning.
constexpr int kCheckSamplesPerCycle = 16;
/// An excitation's period is checked at up to 8192 samples: 64 a cycle (~25 µs of the 500 µs
/// period) answer in about 65 ms, which a console waiting for the reply does not feel.
constexpr int kExcitationSamplesPerCycle = 64;

bool finite(const double* values, int count) {
  for (int i = 0; i < count; ++i)
    if (!std::isfinite(values[i])) return false;
  return true;
}

template <class V>
void copy(const V& from, double* to, int count) {
  for (int i = 0; i < count; ++i) to[i] = from[i];
}

}  // namespace

ArchiMachine::ArchiMachine(const config::ArchiConfig& config, const MachineSettings& settings,
                           link::Segment& segment, drives::DriveInterface& drives)
    : MachineBase(segment, 1.0 / config.control.rate, settings.watchdog_timeout,
                  settings.jog_timeout, settings.stop_deceleration),
      config_(config),
      settings_(settings),
      drives_(drives),
      workspace_(config.model),
      dynamics_(config.model),
      controller_(config.model, config.control),
      check_two_arm_(config.control.preload),
      checker_(dynamics_,
               [&] {
                 trajectory::MoveCheckOptions options;
                 options.stroke_margin = settings.stroke_margin;
                 return options;
               }()),
      jog_(settings.jog_acceleration) {
  setAmplifiers(drives::kAllDrives, "drive", settings.amplifier_ready_timeout);
  telemetry::ChannelDeclaration declaration(segment.channels);
  channelsOf(declaration, std::as_const(record_));
  declaration.publish();
  telemetry::ChannelDeclaration report(segment.report_channels);
  channelsOf(report, comparison_.report());
  report.publish();
  keepChannelTable();
}

// ---- the cycle --------------------------------------------------------------------------

void ArchiMachine::readDrives(std::int64_t now_ns) {
  drives::DriveReadout& readout = readout_;
  readout = drives_.read();
  // Feedback that is not a number faults the machine naming the drive, and the controller
  // runs on the last good values while the drives go off.
  const bool finite = keepFinite(readout.position.data(), last_position_.data(), 4, "position") &
                      keepFinite(readout.velocity.data(), last_velocity_.data(), 4, "velocity");
  superviseAmplifiers(readout.ready, readout.faulted, now_ns);
  superviseLimitSwitches(readout.limit_min_open, readout.limit_max_open);
  raw_position_ = readout.position;
  // Incremental encoders read from wherever they powered up: until homed, the robot is taken
  // to rest at its reference pose, so that jogs have a pose to work from.
  if (!homed() && !provisional_home_ && finite) {
    const std::vector<double>& r = config_.hardware.reference_pose;
    archi::DriveVector at_reference;
    if (dynamics_.kinematics().inverse(archi::Pose(r[0], r[1], r[2]), at_reference))
      home_offset_ = at_reference - raw_position_;
    provisional_home_ = true;
  }
  readout.position += home_offset_;
  if (!initialised() && finite) {
    setInitialised(controller_.reset(readout.position));
    hold_pose_ = controller_.estimate();
    setSetpoint({hold_pose_, archi::Pose::Zero(), archi::Pose::Zero()});
    if (!initialised()) fault("no nacelle pose explains the drive positions at start");
  }
}

void ArchiMachine::prepareSetpoint(std::int64_t now_ns) {
  advanceCheck(now_ns);
  if (recovery_ && state() == MachineState::kEnabled && limitSwitchesOpen() == 0 &&
      workspace_.softLimitExcess(controller_.estimate(), settings_.stroke_margin) == 0.0) {
    recovery_ = false;
    event(link::EventLevel::kInfo, 0,
          "back inside every soft limit, every limit switch closed: limit recovery ended");
  }
  advanceComparison(now_ns);
}

void ArchiMachine::control() {
  const control::ControlOutput& out =
      controller_.step(readout_.position, readout_.velocity, setpoint());
  fk_residual_ = out.estimate.residual;
  if (!readout_.ok) fault("the drives report a fault");
  if (drivesEnabled()) supervise(readout_, out);
  // Commissioning mode caps what reaches the amplifiers, whatever the controller asks.
  applied_ = commissioned(out.applied, archi::maxDriveForce(config_.model));
  valid_ = out.valid;
}

void ArchiMachine::writeDrives() {
  drives_.write(applied_, drivesEnabled() && valid_);
}

// ---- commands ---------------------------------------------------------------------------

void ArchiMachine::beginCheck(int client, std::uint64_t id,
                              const std::array<trajectory::CartesianMove, 2>& plan, int count,
                              bool reply) {
  pending_excitation_ = false;
  pending_moves_ = plan;
  pending_count_ = count;
  pending_index_ = 0;
  beginPendingCheck(client, id, hold_pose_, reply);
  const distribution::ForceDistribution* strategies[] = {&check_two_arm_, &check_min2_,
                                                         &check_min_inf_};
  checker_.start(pending_moves_[0], *strategies[static_cast<int>(controller_.selected())]);
}

bool ArchiMachine::approach(const archi::Pose& target, trajectory::CartesianMove& move) const {
  const archi::Pose gap = target - hold_pose_;
  if (gap.head<2>().norm() <= 1e-4 && std::abs(gap.z()) <= 1e-3) return false;
  // A slow quintic (it peaks at kQuinticPeakToMeanSpeed times its mean speed).
  constexpr double k = trajectory::kQuinticPeakToMeanSpeed;
  const double duration = std::max({0.2, k * gap.head<2>().norm() / settings_.approach_speed,
                                    k * std::abs(gap.z()) / settings_.approach_rotation_speed});
  move = trajectory::CartesianMove(
      hold_pose_, target, trajectory::MotionProfile(trajectory::ProfileKind::kQuintic, duration));
  return true;
}

int ArchiMachine::planTo(const trajectory::CartesianMove& main,
                         std::array<trajectory::CartesianMove, 2>& plan) const {
  int count = approach(main.from(), plan[0]) ? 1 : 0;
  plan[static_cast<std::size_t>(count++)] = main;
  return count;
}

void ArchiMachine::advanceCheck(std::int64_t now_ns) {
  if (!pendingCheckGoesOn(now_ns)) return;
  if (!checker_.advance(pending_excitation_ ? kExcitationSamplesPerCycle : kCheckSamplesPerCycle))
    return;
  const trajectory::MoveVerdict& verdict = checker_.verdict();
  if (verdict.ok() && !pending_excitation_ && ++pending_index_ < pending_count_) {
    const distribution::ForceDistribution* strategies[] = {&check_two_arm_, &check_min2_,
                                                           &check_min_inf_};
    checker_.start(pending_moves_[static_cast<std::size_t>(pending_index_)],
                   *strategies[static_cast<int>(controller_.selected())]);
    return;
  }
  Reply reply = checkedReply(hold_pose_);
  if (!verdict.ok()) {
    char text[link::kTextSize];
    trajectory::describe(verdict, text, sizeof text);
    reject(reply,
           verdict.fault == trajectory::MoveFault::kPose         ? RejectReason::kUnreachable
           : verdict.fault == trajectory::MoveFault::kBadRequest ? RejectReason::kOutOfRange
                                                                 : RejectReason::kLimit,
           "%s", text);
  } else if (reply.status != link::ReplyStatus::kAccepted) {
    // the machine changed while it was checked: said in the reply
  } else if (pending_excitation_) {
    move_count_ = 0;
    excitation_ = pending_excitation;
    excitation_running_ = true;
    move_time_ = 0.0;
    claimMotion(pendingCheck().client, pendingCheck().id, MotionKind::kTrajectory);
    excitationStarted(excitation_);
  } else {
    move_count_ = 0;
    for (int i = 0; i < pending_count_; ++i)
      acceptMove(pendingCheck().client, pending_moves_[static_cast<std::size_t>(i)],
                 pendingCheck().id);
  }
  answerPendingCheck(reply);
}

void ArchiMachine::onExcite(int client, const Command& c, const trajectory::FourierCoefficients& a,
                            const trajectory::FourierCoefficients& b, Reply& reply) {
  const archi::Pose start(c.pose[0], c.pose[1], c.pose[2]);
  // Only from rest at its start: an approach is the client's move, checked and seen as such.
  const archi::Pose gap = start - hold_pose_;
  if (gap.head<2>().norm() > 1e-4 || std::abs(gap.z()) > 1e-3)
    return reject(reply, RejectReason::kBadState,
                  "the robot is at (%.4f, %.4f, %.4f), not at the excitation's start (%.4f, "
                  "%.4f, %.4f): move there first",
                  hold_pose_.x(), hold_pose_.y(), hold_pose_.z(), start.x(), start.y(), start.z());
  pending_excitation.start = hold_pose_;
  pending_excitation.period = c.duration;
  pending_excitation.periods = c.count;
  pending_excitation.a = a;
  pending_excitation.b = b;
  beginCheck(client, c.id, {}, 1);
  pending_excitation_ = true;
  const distribution::ForceDistribution* strategies[] = {&check_two_arm_, &check_min2_,
                                                         &check_min_inf_};
  checker_.start(pending_excitation, *strategies[static_cast<int>(controller_.selected())]);
}

void ArchiMachine::acceptMove(int client, const trajectory::CartesianMove& move, std::uint64_t id) {
  excitation_running_ = false;
  moves_[static_cast<std::size_t>(move_count_)] = move;
  ++move_count_;
  if (move_count_ == 1) {
    move_index_ = 0;
    move_time_ = 0.0;
  }
  claimMotion(client, id, MotionKind::kTrajectory);
}

void ArchiMachine::onJog(int client, const Command& c, std::int64_t now_ns, Reply& reply) {
  if (c.axis < 0 || c.axis >= 3 + archi::kDriveCount)
    return reject(reply, RejectReason::kOutOfRange,
                  "jog axis %d: expected 0-2 (x, y, θ) or 3-6 (drives 1-4)", c.axis);
  // Unhomed, the pose is only assumed: drive jogs, slowly, the operator watching the robot.
  if (!homed() && c.axis < 3)
    return reject(reply, RejectReason::kBadState,
                  "not homed: drive jogs only (axes 3-6), then home at the reference pose");
  const bool slow = recovery_ || !homed();
  const double limit = commissionedSpeed(
      slow
          ? (c.axis < 3 ? settings_.recovery_jog_speed[c.axis] : settings_.recovery_drive_jog_speed)
          : (c.axis < 3 ? settings_.jog_max_speed[c.axis] : settings_.drive_jog_max_speed));
  // In limit recovery and commissioning a faster jog is clamped to the mode's speed, and the
  // reply says so: a refusal for the console's default speed would leave the operator stuck.
  link::Command jog = c;
  const bool clamped = (slow || commissioning() > 0.0) && std::isfinite(jog.velocity) &&
                       std::abs(jog.velocity) > limit;
  if (clamped) jog.velocity = std::copysign(limit, jog.velocity);
  bool starts = false;
  if (!admitJog(client, jog, limit, reply, starts)) return;
  if (starts) {
    jog_.start(hold_pose_);
    claimMotion(client, c.id, MotionKind::kJog);
  }
  takeJog(jog, now_ns);
  if (clamped)
    link::formatText(reply.text, sizeof reply.text, "%s: jog speed clamped to %.3f %s",
                     recovery_  ? "limit recovery"
                     : !homed() ? "not homed"
                                : "commissioning",
                     limit, c.axis == 2 ? "rad/s" : "m/s");
}

bool ArchiMachine::homeAt(const double* pose, char* why, std::size_t size) {
  const archi::Pose at(pose[0], pose[1], pose[2]);
  const archi::PoseVerdict v = workspace_.check(at, 0.0);
  archi::DriveVector q;
  if (!v.ok() || !dynamics_.kinematics().inverse(at, q)) {
    archi::describe(v, why, size);
    return false;
  }
  const archi::DriveVector change = q - raw_position_ - home_offset_;
  home_offset_ = q - raw_position_;
  std::snprintf(why, size,
                "at (%.4f, %.4f, %.4f), drive offsets moved by %.1f, %.1f, %.1f, %.1f mm", at.x(),
                at.y(), at.z(), 1e3 * change[0], 1e3 * change[1], 1e3 * change[2], 1e3 * change[3]);
  return true;
}

bool ArchiMachine::admitMove(Reply& reply) {
  if (state() != MachineState::kEnabled) {
    reject(reply, RejectReason::kBadState, "cannot start a move while %s",
           link::stateName(state()).data());
    return false;
  }
  if (recovery_) {
    reject(reply, RejectReason::kBadState,
           "limit recovery: only slow jogs until the robot is back inside its soft limits");
    return false;
  }
  return noCheckPending(reply);
}

void ArchiMachine::onJogStep(int client, const Command& c, Reply& reply) {
  const double turn = 2.0 * std::numbers::pi;
  if (c.axis < 0 || c.axis >= 3)
    return reject(reply, RejectReason::kOutOfRange, "jog step axis %d: expected 0-2 (x, y, θ)",
                  c.axis);
  if (!std::isfinite(c.step) || !std::isfinite(c.velocity))
    return reject(reply, RejectReason::kNotFinite, "jog step or velocity is not finite");
  const double speed = std::abs(c.velocity);
  const double top = commissionedSpeed(settings_.jog_max_speed[c.axis]);
  if (!(speed > 0.0) || speed > top || std::abs(c.step) > 0.2 * turn)
    return reject(reply, RejectReason::kOutOfRange,
                  "jog step %.4f at %.3f: speed must be in (0, %.3f], step within 1.26", c.step,
                  c.velocity, top);
  archi::Pose goal = hold_pose_;
  goal[c.axis] += c.step;
  double duration = 0.0;
  if (!jogStepDuration(c, settings_.max_move_duration, c.axis == 2 ? "rad" : "m", duration, reply))
    return;
  return beginCheck(client, c.id,
                    {trajectory::CartesianMove(
                         hold_pose_, goal,
                         trajectory::MotionProfile(trajectory::ProfileKind::kQuintic, duration)),
                     trajectory::CartesianMove()},
                    1);
}

void ArchiMachine::onMoveTo(int client, const Command& c, Reply& reply) {
  if (!moveTimingOk(c, settings_.min_move_duration, settings_.max_move_duration, reply)) return;
  return beginCheck(
      client, c.id,
      {trajectory::CartesianMove(
           hold_pose_, archi::Pose(c.pose[0], c.pose[1], c.pose[2]),
           trajectory::MotionProfile(static_cast<trajectory::ProfileKind>(c.profile), c.duration)),
       trajectory::CartesianMove()},
      1);
}

bool ArchiMachine::presetMove(std::string_view name, trajectory::CartesianMove& move) {
  if (name == "archi-paper") {
    move = trajectory::archiPaperMove();
  } else if (name == "archi-paper-return") {
    move = trajectory::archiPaperReturnMove();
  } else {
    return false;
  }
  return true;
}

void ArchiMachine::onRunPreset(int client, const Command& c, std::string_view name, Reply& reply) {
  // Presets: the paper's 400 ms move and its return, each after a slow approach to its
  // start if the nacelle is not there already.
  trajectory::CartesianMove main_move;
  if (!presetMove(name, main_move))
    return reject(reply, RejectReason::kOutOfRange,
                  "preset '%.*s': ARCHI has archi-paper and archi-paper-return",
                  static_cast<int>(name.size()), name.data());
  std::array<trajectory::CartesianMove, 2> plan;
  const int count = planTo(main_move, plan);
  return beginCheck(client, c.id, plan, count);
}

void ArchiMachine::onRunExperiment(int client, const Command& c, std::string_view name,
                                   Reply& reply) {
  if (name != "strategy-comparison")
    return reject(reply, RejectReason::kUnsupported,
                  "experiment '%.*s': ARCHI runs strategy-comparison",
                  static_cast<int>(name.size()), name.data());
  if (state() != MachineState::kEnabled || checkPending() || comparison_.active())
    return reject(reply, RejectReason::kBadState,
                  "a comparison needs the machine enabled and idle (%s)",
                  link::stateName(state()).data());
  trajectory::CartesianMove move;
  const std::string_view preset = link::nameOf(c.preset);
  if (!preset.empty()) {
    if (!presetMove(preset, move))
      return reject(reply, RejectReason::kOutOfRange,
                    "preset '%.*s': ARCHI has archi-paper and archi-paper-return",
                    static_cast<int>(preset.size()), preset.data());
  } else {
    if (!finite(c.pose, 3) || !std::isfinite(c.duration))
      return reject(reply, RejectReason::kNotFinite, "comparison pose or duration is not finite");
    if (!(c.duration >= settings_.min_move_duration) || c.duration > settings_.max_move_duration ||
        c.profile < 0 || c.profile > 2)
      return reject(reply, RejectReason::kOutOfRange,
                    "comparison duration %.3f s or profile %d out of range", c.duration, c.profile);
    move = trajectory::CartesianMove(
        hold_pose_, archi::Pose(c.pose[0], c.pose[1], c.pose[2]),
        trajectory::MotionProfile(static_cast<trajectory::ProfileKind>(c.profile), c.duration));
  }
  comparison_.start(client, generationOf(client), c.id, move, hold_pose_, controller_.selected());
  event(link::EventLevel::kInfo, 0, "comparison run: one move per strategy, client %d", client);
}

void ArchiMachine::onSetSettings(const Command& c, Reply& reply) {
  // Checked together first: a command that changes both applies both or neither.
  const double* strategy = link::settingIn(c, "strategy");
  const double* preload = link::settingIn(c, "preload");
  if (strategy && !(*strategy == 0.0 || *strategy == 1.0 || *strategy == 2.0))
    return reject(reply, RejectReason::kOutOfRange,
                  "strategy %g: expected 0 (two-arm), 1 (min-2), 2 (min-inf)", *strategy);
  if (c.duration < 0.0 || c.duration > settings_.max_blend_time)
    return reject(reply, RejectReason::kOutOfRange, "blend time %.3f s: expected [0, %.1f]",
                  c.duration, settings_.max_blend_time);
  if (preload && std::abs(*preload) > settings_.max_preload)
    return reject(reply, RejectReason::kOutOfRange, "preload %.1f N beyond ±%.0f N", *preload,
                  settings_.max_preload);
  if (strategy) {
    const auto s = static_cast<distribution::Strategy>(static_cast<int>(*strategy));
    controller_.selectStrategy(s, c.duration);
    event(link::EventLevel::kInfo, 0, "strategy %s (blend %.0f ms)",
          distribution::strategyName(s).data(), 1e3 * c.duration);
  }
  if (preload) {
    controller_.setPreload(*preload);
    check_two_arm_.setPreload(*preload);
    config_.control.preload = *preload;
  }
}

void ArchiMachine::onSetGains(const Command& c, Reply& reply) {
  const bool busy = state() == MachineState::kMoving || state() == MachineState::kStopping ||
                    checkPending() || comparison_.active();
  if (!admitGains(c, settings_.min_natural_frequency, settings_.max_natural_frequency,
                  settings_.min_damping_ratio, settings_.max_damping_ratio, config_.control.rate,
                  busy, reply))
    return;
  controller_.setGains(c.gains[0], c.gains[1]);
  config_.control.natural_frequency = c.gains[0];
  config_.control.damping_ratio = c.gains[1];
}

// ---- comparison runs --------------------------------------------------------------------

void ArchiMachine::advanceComparison(std::int64_t now_ns) {
  if (!comparison_.active() || state() != MachineState::kEnabled || checkPending()) return;
  // Its client owns every move of the comparison; gone between two runs, it gets no more.
  if (!clientAlive(comparison_.client(), comparison_.generation(), now_ns))
    return failComparison("its client went silent");
  comparison_.advance(*this, hold_pose_);
}

void ArchiMachine::failComparison(const char* why) {
  comparison_.fail(*this, why, hold_pose_, settings_.max_blend_time > 0.05 ? 0.05 : 0.0);
}

void ArchiMachine::selectComparisonStrategy(distribution::Strategy strategy, double blend_time) {
  controller_.selectStrategy(strategy, blend_time);
}

int ArchiMachine::startComparisonMove(int client, std::uint64_t id,
                                      const trajectory::CartesianMove& move) {
  std::array<trajectory::CartesianMove, 2> plan;
  const int count = planTo(move, plan);
  beginCheck(client, id, plan, count, false);
  return count - 1;
}

void ArchiMachine::returnForComparison(int client, std::uint64_t id, const archi::Pose& start) {
  std::array<trajectory::CartesianMove, 2> plan;
  if (approach(start, plan[0])) beginCheck(client, id, plan, 1, false);
}

void ArchiMachine::comparisonEvent(link::EventLevel level, const char* text) {
  event(level, 0, "%s", text);
}

// ---- motion -----------------------------------------------------------------------------

void ArchiMachine::hold(const archi::Pose& pose) {
  hold_pose_ = pose;
  holdSetpoint(pose);
  move_count_ = 0;
  excitation_running_ = false;
}

trajectory::CartesianSetpoint ArchiMachine::nextSetpoint(std::int64_t now_ns) {
  switch (motion()) {
    case MotionKind::kNone:
      // Drives off: follow the robot so that enabling starts from where it is.
      return {controller_.estimate(), archi::Pose::Zero(), archi::Pose::Zero()};
    case MotionKind::kHold:
      return {hold_pose_, archi::Pose::Zero(), archi::Pose::Zero()};
    case MotionKind::kTrajectory: {
      move_time_ += advance();
      if (excitation_running_) {
        if (move_time_ < excitation_.duration()) return excitation_.at(move_time_);
        return completeMotion(excitation_.start);
      }
      const trajectory::CartesianMove& move = moves_[static_cast<std::size_t>(move_index_)];
      if (move_time_ < move.duration()) return move.at(move_time_);
      if (move_index_ + 1 < move_count_) {
        ++move_index_;
        move_time_ = 0.0;
        return moves_[static_cast<std::size_t>(move_index_)].at(0.0);
      }
      return completeMotion(move.to());
    }
    case MotionKind::kJog: {
      jogVelocityAt(now_ns);
      archi::Pose target = archi::Pose::Zero();
      if (jogAxis() < 3) {
        target[jogAxis()] = commandedJogVelocity();
      } else {
        // One drive alone cannot move an over-actuated robot: move the nacelle the least
        // that moves drive i at the asked speed; the others follow.
        const archi::DriveJacobian jm = dynamics_.kinematics().jacobian(setpoint().pose);
        archi::DriveVector drive = archi::DriveVector::Zero();
        drive[jogAxis() - 3] = commandedJogVelocity();
        target = archi::ArchiKinematics::nacelleVelocity(jm, drive);
      }
      jog_.setTargetVelocity(target);
      const trajectory::CartesianSetpoint& next = jog_.step(advance());
      // Refuse to go where the robot could not stop in time: look at the stopping point.
      archi::Pose stopping = next.pose;
      for (int axis = 0; axis < 3; ++axis)
        stopping[axis] += next.velocity[axis] * std::abs(next.velocity[axis]) /
                          (2.0 * settings_.jog_acceleration[axis]);
      if (recovery_ && limitSwitchesOpen() != 0) {
        // Away from an open switch only: the drives' velocities this step asks for.
        const archi::DriveVector drive_velocity =
            dynamics_.kinematics().jacobian(next.pose) * next.velocity;
        char why[link::kTextSize];
        if (headsIntoOpenSwitch(drive_velocity.data(), 4, why, sizeof why))
          return stopJogAtLimit(next, why);
      }
      if (recovery_) {
        // Back inside, or at least no further out than the setpoint already is.
        const double limit = settings_.stroke_margin;
        if (workspace_.softLimitExcess(stopping, limit) >
            workspace_.softLimitExcess(setpoint().pose, limit) + 1e-9)
          return stopJogAtLimit(next, "limit recovery: only jogs back inside the soft limits");
      } else {
        const archi::PoseVerdict v = workspace_.check(stopping, settings_.stroke_margin);
        if (!v.ok()) {
          char why[160];
          archi::describe(v, why, sizeof why);
          return stopJogAtLimit(next, why);
        }
      }
      if (commandedJogVelocity() == 0.0 && jog_.atRest()) return completeMotion(next.pose);
      return next;
    }
    case MotionKind::kStop:
      return stepStop();
  }
  return setpoint();
}

void ArchiMachine::onStateChange(MachineState next) {
  if (next != MachineState::kMoving) cancelPendingCheck(link::stateName(next).data());
  if (next == MachineState::kDisabled || next == MachineState::kFault ||
      next == MachineState::kEstop)
    recovery_ = false;
}

void ArchiMachine::onAbandon(const char* why) {
  move_count_ = 0;
  excitation_running_ = false;
  failComparison(why);
}

void ArchiMachine::onReset() {
  saturated_cycles_ = 0;
}

bool ArchiMachine::canEnable(bool recovery, Reply& reply) {
  if (fk_residual_ > settings_.max_enable_residual) {
    const std::uint32_t changed = drives_.recalibrated();
    char drives[48] = "";
    for (int i = 0, n = 0; i < 4; ++i)
      if ((changed & (1u << i)) != 0)
        n += std::snprintf(drives + n, sizeof drives - static_cast<std::size_t>(n), "%s%d",
                           n == 0 ? "" : ", ", i + 1);
    if (changed != 0)
      reject(reply, RejectReason::kBadState,
             "the drive positions disagree by %.1f mm (no pose explains them): the calibration "
             "of drive %s changed since start; check its position-offset and -scale",
             1e3 * fk_residual_, drives);
    else
      reject(reply, RejectReason::kBadState,
             "the drive positions disagree by %.1f mm (no pose explains them): check the "
             "drives' position-offset and -scale",
             1e3 * fk_residual_);
    return false;
  }
  if (!switchesAllowEnable(recovery, reply)) return false;
  const archi::Pose here = controller_.estimate();
  const archi::PoseVerdict v = workspace_.check(here, settings_.stroke_margin);
  recovery_ = false;
  if (v.ok() && limitSwitchesOpen() != 0) {
    recovery_ = true;
    event(link::EventLevel::kWarning, 0,
          "enabled in LIMIT RECOVERY (a limit switch is open): slow jogs away from it only");
    return true;
  }
  if (v.ok()) return true;
  char why[160];
  archi::describe(v, why, sizeof why);
  if (!std::isfinite(workspace_.softLimitExcess(here, settings_.stroke_margin))) {
    reject(reply, RejectReason::kUnreachable, "cannot enable here: %s", why);
    return false;
  }
  if (!recovery) {
    reject(reply, RejectReason::kLimit,
           "beyond a soft limit: %s; enable in limit recovery to jog back inside", why);
    return false;
  }
  recovery_ = true;
  event(link::EventLevel::kWarning, 0, "enabled in LIMIT RECOVERY (%s): slow jogs back inside only",
        why);
  return true;
}

// ---- safety -----------------------------------------------------------------------------

void ArchiMachine::supervise(const drives::DriveReadout& readout,
                             const control::ControlOutput& out) {
  if (!readout.position.allFinite() || !readout.velocity.allFinite())
    return fault("non-finite drive feedback");
  if (!out.valid || !out.applied.allFinite() || !out.estimate.pose.allFinite())
    return fault("controller output not finite (no pose explains the drive positions)");
  const archi::ArchiModel& m = config_.model;
  bool saturated = false;
  std::uint32_t at_limit = 0;  // drives past their force limit this cycle
  for (int i = 0; i < archi::kDriveCount; ++i) {
    const archi::DriveLimits& d = m.drives[static_cast<std::size_t>(i)];
    // The commanded motion stops at the soft limit; the measured carriage may pass it by the
    // following error only. In limit recovery the jog's own rule keeps it from going further.
    const double low = d.stroke_min + settings_.stroke_margin - settings_.stroke_trip_tolerance,
                 high = d.stroke_max - settings_.stroke_margin + settings_.stroke_trip_tolerance;
    const bool first = state() != MachineState::kFault;  // the first reason names its drive
    if (!recovery_ && (readout.position[i] < low || readout.position[i] > high)) {
      if (first) setFaultDrives(1u << i);
      return fault("drive %d at %.4f m beyond its soft stroke [%.4f, %.4f] m", i + 1,
                   readout.position[i], low, high);
    }
    if (std::abs(readout.velocity[i]) > settings_.speed_trip_factor * d.max_speed) {
      if (first) setFaultDrives(1u << i);
      return fault("drive %d at %.3f m/s beyond its speed limit %.3f m/s", i + 1,
                   readout.velocity[i], d.max_speed);
    }
    if (std::abs(out.applied[i]) > d.max_force) {
      saturated = true;
      at_limit |= 1u << i;
    }
  }
  saturated_cycles_ = saturated ? saturated_cycles_ + 1 : 0;
  if (saturated_cycles_ * period() > settings_.saturation_trip_time) {
    if (state() != MachineState::kFault) setFaultDrives(at_limit);
    return fault("drive forces saturated for over %.0f ms", 1e3 * settings_.saturation_trip_time);
  }
  const archi::PoseVerdict v = workspace_.check(out.estimate.pose);
  const bool recoverable =
      v.fault == archi::PoseFault::kOutOfStroke || v.fault == archi::PoseFault::kThetaRange ||
      v.fault == archi::PoseFault::kNearFlatArm || v.fault == archi::PoseFault::kNearVerticalArm;
  if (!v.ok() && !(recovery_ && recoverable)) {
    char why[160];
    archi::describe(v, why, sizeof why);
    return fault("nacelle left the workspace: %s", why);
  }
  const double xy_error = out.error.head<2>().norm();
  if (xy_error > settings_.following_error_trip)
    return fault("following error %.2f mm beyond %.2f mm", 1e3 * xy_error,
                 1e3 * settings_.following_error_trip);
  if (std::abs(out.error.z()) > settings_.following_error_trip_theta)
    return fault("following error %.2f deg beyond %.2f deg", units::degrees(out.error.z()),
                 units::degrees(settings_.following_error_trip_theta));
}

// ---- records ----------------------------------------------------------------------------

void ArchiMachine::publish(std::int64_t now_ns, const CycleTiming& timing) {
  const drives::DriveReadout& readout = readout_;
  const control::ControlOutput& out = controller_.output();
  // ẍ from the estimated velocity, through two first-order 50 Hz stages (−3 dB at ~32 Hz,
  // 6 ms of delay). At rest the controller holds the pose between two 1 µm encoder counts, and
  // the velocity flips by a count a cycle: one 100 Hz stage passed that as θ̈ of 5.7 rad/s²
  // rms, a solid band in the plot. A move's acceleration lies below 10 Hz and passes.
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * 50.0 * period());
  acceleration_stage_ +=
      alpha * ((out.velocity - previous_velocity_) / period() - acceleration_stage_);
  acceleration_estimate_ += alpha * (acceleration_stage_ - acceleration_estimate_);
  previous_velocity_ = out.velocity;
  comparison_.measure(!checkPending() && motion() == MotionKind::kTrajectory, move_index_, readout,
                      out, acceleration_estimate_);

  telemetry::ArchiRecord& r = record_;
  r.strategy = static_cast<std::uint32_t>(controller_.selected());
  r.blend = out.blend;
  copy(readout.position, r.q, 4);
  copy(readout.velocity, r.q_dot, 4);
  copy(setpoint().pose, r.x_desired, 3);
  copy(setpoint().velocity, r.x_dot_desired, 3);
  copy(out.estimate.pose, r.x, 3);
  copy(out.error, r.error, 3);
  copy(out.velocity, r.x_dot, 3);
  copy(acceleration_estimate_, r.x_ddot, 3);
  copy(out.wrench, r.wrench, 3);
  copy(drivesEnabled() ? applied_ : archi::DriveVector::Zero(), r.applied, 4);
  for (int k = 0; k < distribution::kStrategyCount; ++k) {
    const distribution::DistributionResult& d = out.strategies[static_cast<std::size_t>(k)];
    copy(d.forces, r.strategy_forces[k], 4);
    copy(d.null_projection, r.strategy_null[k], 4);
    r.strategy_max_abs[k] = d.max_abs;
    r.strategy_norm2[k] = d.norm2;
    r.strategy_lambda[k] = d.lambda;
  }
  r.fk_residual = out.estimate.residual;
  r.preload = config_.control.preload;
  r.comparison_run = comparison_.measuringRun();

  link::TelemetrySample& s = sample_;
  fillTelemetry(s, timing);
  s.excitation_period =
      excitationPeriod(excitation_running_, move_time_, excitation_.period, excitation_.periods);
  telemetry::ChannelValues values(s.channels);
  channelsOf(values, std::as_const(r));
  publishTelemetry(s);

  link::Status& st = status_;
  fillStatus(st, now_ns, timing);
  copy(out.estimate.pose, st.pose, 3);
  st.drive_limit = archi::maxDriveForce(config_.model);
  st.natural_frequency = config_.control.natural_frequency;
  st.damping_ratio = config_.control.damping_ratio;
  st.recovery = recovery_ ? 1u : 0u;
  comparison_.fillStatus(st);
  writeStatus(st);
}

}  // namespace nacelle::machine
