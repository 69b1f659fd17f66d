// SPDX-License-Identifier: GPL-3.0-or-later
#include "linear_axis_machine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "link/link_names.hpp"
#include "telemetry/telemetry_channels.hpp"

namespace nacelle::linear_axis {

using link::RejectReason;

LinearAxisMachine::LinearAxisMachine(const LinearAxisConfig& config, const Settings&,
                                     link::Segment& segment, AxisInterface& axis)
    : MachineBase(segment, 1.0 / config.rate, 0.25, 0.2, planar::Pose(2.0, 2.0, 1.0)),
      config_(config),
      axis_(axis),
      jog_(planar::Pose(kJogAcceleration, kJogAcceleration, 1.0)),
      force_limit_(config.max_force) {
  setAmplifiers(1u, "drive", 0.5);
  setGains(config.natural_frequency, config.damping_ratio);
  telemetry::ChannelDeclaration declaration(segment.channels);
  linearAxisChannels(declaration, AxisSample{});
  declaration.publish();
  keepChannelTable();
}

void LinearAxisMachine::setGains(double natural_frequency, double damping_ratio) {
  const double w = 2.0 * std::numbers::pi * natural_frequency;
  kp_ = w * w;
  kd_ = 2.0 * damping_ratio * w;
}

void LinearAxisMachine::readDrives(std::int64_t now_ns) {
  const AxisReadout r = axis_.read();
  double x = r.position;
  keepFinite(&x, &last_position_, 1, "position");
  superviseAmplifiers(r.ready ? 1u : 0u, r.faulted ? 1u : 0u, now_ns);
  velocity_ = std::isfinite(r.velocity) ? r.velocity : 0.0;
  position_ = x;
  if (!initialised()) {
    setInitialised(true);
    hold(estimatePose());
  }
}

void LinearAxisMachine::control() {
  const trajectory::CartesianSetpoint& sp = setpoint();
  const double error = sp.pose.x() - position_;
  // The model's feed-forward and a PD on the error: m (ẍ_d + kp e + kd ė) + c ẋ_d.
  const double asked =
      config_.mass * (sp.acceleration.x() + kp_ * error + kd_ * (sp.velocity.x() - velocity_)) +
      config_.friction * sp.velocity.x();
  force_ = std::clamp(asked, -force_limit_, force_limit_);
  force_ = commissioned(planar::Pose(force_, 0.0, 0.0), force_limit_).x();
  if (drivesEnabled()) {
    if (position_ < config_.stroke_min - kStrokeTolerance ||
        position_ > config_.stroke_max + kStrokeTolerance)
      fault("the carriage at %.4f m left its stroke [%.3f, %.3f] m", position_, config_.stroke_min,
            config_.stroke_max);
    else if (std::abs(error) > kMaxFollowingError)
      fault("following error %.1f mm beyond %.0f mm", 1e3 * error, 1e3 * kMaxFollowingError);
  }
}

void LinearAxisMachine::writeDrives() {
  axis_.write(force_, drivesEnabled());
}

trajectory::CartesianSetpoint LinearAxisMachine::nextSetpoint(std::int64_t now_ns) {
  const planar::Pose at_hold(hold_, 0.0, 0.0);
  switch (motion()) {
    case link::MotionKind::kNone:
      return {estimatePose(), planar::Pose::Zero(), planar::Pose::Zero()};
    case link::MotionKind::kHold:
      return {at_hold, planar::Pose::Zero(), planar::Pose::Zero()};
    case link::MotionKind::kTrajectory:
      move_time_ += advance();
      if (move_time_ < move_.duration()) return move_.at(move_time_);
      return completeMotion(move_.to());
    case link::MotionKind::kJog: {
      jogVelocityAt(now_ns);
      jog_.setTargetVelocity(planar::Pose(commandedJogVelocity(), 0.0, 0.0));
      const trajectory::CartesianSetpoint& next = jog_.step(advance());
      // Where it would stop from here: a jog never takes the carriage past its stroke.
      const double v = next.velocity.x();
      const double stopping = next.pose.x() + v * std::abs(v) / (2.0 * kJogAcceleration);
      if (!inStroke(stopping)) return stopJogAtLimit(next, "reached the end of the stroke");
      if (commandedJogVelocity() == 0.0 && jog_.atRest()) return completeMotion(next.pose);
      return next;
    }
    case link::MotionKind::kStop:
      return stepStop();
  }
  return setpoint();
}

void LinearAxisMachine::hold(const planar::Pose& pose) {
  hold_ = pose.x();
  holdSetpoint(planar::Pose(hold_, 0.0, 0.0));
}

void LinearAxisMachine::onJog(int client, const link::Command& c, std::int64_t now_ns,
                              link::Reply& reply) {
  if (c.axis != 0)
    return reject(reply, RejectReason::kOutOfRange, "jog axis %d: the linear axis jogs 0 (x)",
                  c.axis);
  const double limit = commissionedSpeed(config_.max_speed);
  bool starts = false;
  if (!admitJog(client, c, limit, reply, starts)) return;
  if (starts) {
    const double v = c.velocity;
    if (!inStroke(hold_ + v * std::abs(v) / (2.0 * kJogAcceleration) + std::copysign(1e-3, v)))
      return reject(reply, RejectReason::kUnreachable, "jog refused: at the end of the stroke");
    jog_.start(planar::Pose(hold_, 0.0, 0.0));
    claimMotion(client, c.id, link::MotionKind::kJog);
  }
  takeJog(c, now_ns);
}

bool LinearAxisMachine::admitMove(link::Reply& reply) {
  if (state() == link::MachineState::kEnabled) return true;
  reject(reply, RejectReason::kBadState, "cannot start a move while %s",
         link::stateName(state()).data());
  return false;
}

void LinearAxisMachine::onJogStep(int, const link::Command&, link::Reply& reply) {
  reject(reply, RejectReason::kUnsupported, "the linear axis takes jogs and moves, no jog steps");
}

void LinearAxisMachine::onRunPreset(int, const link::Command&, std::string_view name,
                                    link::Reply& reply) {
  reject(reply, RejectReason::kUnsupported, "the linear axis has no preset '%.*s'",
         static_cast<int>(name.size()), name.data());
}

void LinearAxisMachine::onMoveTo(int client, const link::Command& c, link::Reply& reply) {
  if (!moveTimingOk(c, 0.05, 60.0, reply)) return;
  if (c.pose[1] != 0.0 || c.pose[2] != 0.0)
    return reject(reply, RejectReason::kOutOfRange,
                  "the linear axis moves along x only: y and theta must be 0");
  if (!inStroke(c.pose[0]))
    return reject(reply, RejectReason::kUnreachable, "%.4f m is outside the stroke [%.3f, %.3f] m",
                  c.pose[0], config_.stroke_min, config_.stroke_max);
  const trajectory::CartesianMove move(
      planar::Pose(hold_, 0.0, 0.0), planar::Pose(c.pose[0], 0.0, 0.0),
      trajectory::MotionProfile(static_cast<trajectory::ProfileKind>(c.profile), c.duration));
  // The whole move at once: one axis, a few hundred instants, far below a period's work.
  constexpr int kInstants = 400;
  double peak_speed = 0.0, peak_force = 0.0;
  for (int k = 0; k <= kInstants; ++k) {
    const trajectory::CartesianSetpoint p = move.at(move.duration() * k / kInstants);
    peak_speed = std::max(peak_speed, std::abs(p.velocity.x()));
    peak_force = std::max(peak_force, std::abs(config_.mass * p.acceleration.x() +
                                               config_.friction * p.velocity.x()));
  }
  if (peak_speed > config_.max_speed)
    return reject(reply, RejectReason::kLimit, "peak speed %.3f m/s beyond %.3f m/s: move slower",
                  peak_speed, config_.max_speed);
  // 80 % of the limit: the rest for the feedback.
  if (peak_force > 0.8 * force_limit_)
    return reject(reply, RejectReason::kLimit,
                  "peak force %.1f N beyond 80 %% of %.0f N: move slower", peak_force,
                  force_limit_);
  move_ = move;
  move_time_ = 0.0;
  claimMotion(client, c.id, link::MotionKind::kTrajectory);
}

void LinearAxisMachine::onSetGains(const link::Command& c, link::Reply& reply) {
  if (!gainsInRange(c, 1.0, 50.0, 0.3, 2.0, config_.rate, reply)) return;
  if (state() == link::MachineState::kMoving)
    return reject(reply, RejectReason::kBadState, "gains change only at rest");
  setGains(c.gains[0], c.gains[1]);
}

void LinearAxisMachine::onSetSettings(const link::Command& c, link::Reply& reply) {
  const double* limit = link::settingIn(c, "force_limit");
  if (limit && !(*limit > 0.0 && *limit <= config_.max_force))
    return reject(reply, RejectReason::kOutOfRange, "force_limit %.1f N: expected (0, %.0f] N",
                  *limit, config_.max_force);
  if (limit) force_limit_ = *limit;
}

void LinearAxisMachine::publish(std::int64_t now_ns, const machine::CycleTiming& timing) {
  link::TelemetrySample& s = sample_;
  fillTelemetry(s, timing);
  const AxisSample a{position_,
                     velocity_,
                     setpoint().pose.x(),
                     setpoint().pose.x() - position_,
                     drivesEnabled() ? force_ : 0.0,
                     force_limit_,
                     commissionedSpeed(config_.max_speed)};
  telemetry::ChannelValues values(s.channels);
  linearAxisChannels(values, a);
  publishTelemetry(s);
  link::Status& st = status_;
  fillStatus(st, now_ns, timing);
  st.pose[0] = position_;
  st.drive_limit = force_limit_;
  st.natural_frequency = std::sqrt(kp_) / (2.0 * std::numbers::pi);
  st.damping_ratio = kd_ / (2.0 * std::sqrt(kp_));
  writeStatus(st);
}

}  // namespace nacelle::linear_axis
