#include "machine/machine_base.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "link/link_names.hpp"

namespace nacelle::machine {
namespace {

constexpr int kCommandsPerClientPerCycle = 4;

}  // namespace

MachineBase::MachineBase(link::Segment& segment, double period, double watchdog_timeout,
                         double jog_timeout, const archi::Pose& stop_deceleration)
    : segment_(segment),
      period_(period),
      watchdog_timeout_(watchdog_timeout),
      stop_(stop_deceleration),
      jog_timeout_(jog_timeout) {}

void MachineBase::beginCycle(std::int64_t now_ns) {
  if (shutdown_) {
    shutdown_ = false;
    if (drives_enabled_) startStop(true, "shutting down");
  }
  drainCommands(now_ns);
  if (state_ == MachineState::kMoving && !ownerAlive(now_ns)) {
    event(link::EventLevel::kWarning, 0, "watchdog: client %d silent for over %.0f ms, stopping",
          owner_, 1e3 * watchdog_timeout_);
    startStop(false, "watchdog");
  }
}

void MachineBase::drainCommands(std::int64_t now_ns) {
  for (int client = 0; client < static_cast<int>(link::kClientSlots); ++client) {
    link::ClientSlot& slot = segment_.clients[client];
    const std::uint32_t generation = slot.generation.load(std::memory_order_acquire);
    link::Command command;
    for (int n = 0; n < kCommandsPerClientPerCycle && slot.commands.pop(command); ++n) {
      // A command of a previous owner of this slot: that client is gone, drop it unanswered.
      if ((command.id >> 32) != generation) continue;
      reply_ = link::Reply{};
      reply_.command_id = command.id;
      reply_.cycle = cycle_;
      reply_.status = link::ReplyStatus::kAccepted;
      reply_deferred_ = false;
      if (!executeCommon(client, command, reply_)) execute(client, command, now_ns, reply_);
      if (reply_deferred_) continue;  // answered when its check ends
      if (reply_.status == link::ReplyStatus::kRejected)
        event(link::EventLevel::kWarning, static_cast<std::uint32_t>(reply_.reason),
              "client %d: command %u rejected: %s", client, static_cast<unsigned>(command.type),
              reply_.text);
      slot.replies.push(reply_);  // a client that does not read its replies loses them
    }
  }
}

bool MachineBase::executeCommon(int client, const link::Command& c, link::Reply& reply) {
  const bool moving = state_ == MachineState::kMoving || state_ == MachineState::kStopping;
  switch (c.type) {
    case link::CommandType::kEnable:
      if (state_ == MachineState::kFault) {
        reject(reply, link::RejectReason::kBadState, "in fault (%s): reset first", fault_text_);
        return true;
      }
      if (state_ != MachineState::kDisabled) return true;  // already enabled: nothing to do
      if (!canEnable(reply)) return true;
      hold(estimatePose());
      drives_enabled_ = true;
      enterState(MachineState::kEnabled);
      return true;
    case link::CommandType::kDisable:
      if (state_ == MachineState::kEnabled) {
        drives_enabled_ = false;
        motion_ = MotionKind::kNone;
        enterState(MachineState::kDisabled);
      } else if (moving) {
        startStop(true, "disable requested while moving");
      }
      return true;
    case link::CommandType::kEstop:
      event(link::EventLevel::kWarning, 0, "e-stop from client %d", client);
      if (drives_enabled_) startStop(true, "e-stop");
      return true;
    case link::CommandType::kReset:
      if (state_ == MachineState::kFault) {
        fault_text_[0] = '\0';
        initialised_ = false;  // re-estimate from scratch
        onReset();
        enterState(MachineState::kDisabled);
      }
      return true;
    case link::CommandType::kAbort:
      if (state_ == MachineState::kMoving) startStop(false, "abort");
      return true;
    default:
      return false;
  }
}

void MachineBase::reject(link::Reply& reply, link::RejectReason reason, const char* format, ...) {
  reply.status = link::ReplyStatus::kRejected;
  reply.reason = reason;
  va_list args;
  va_start(args, format);
  std::vsnprintf(reply.text, sizeof reply.text, format, args);
  va_end(args);
}

bool MachineBase::admitJog(int client, const link::Command& c, double limit, link::Reply& reply,
                           bool& starts) const {
  if (!std::isfinite(c.velocity)) {
    reject(reply, link::RejectReason::kNotFinite, "jog velocity is not finite");
    return false;
  }
  if (std::abs(c.velocity) > limit) {
    reject(reply, link::RejectReason::kOutOfRange, "jog velocity %.3f beyond the jog limit %.3f",
           c.velocity, limit);
    return false;
  }
  const bool refresh = state_ == MachineState::kMoving && motion_ == MotionKind::kJog;
  if (refresh && client != owner_) {
    reject(reply, link::RejectReason::kNotOwner, "client %d is jogging", owner_);
    return false;
  }
  if (!refresh && state_ != MachineState::kEnabled) {
    reject(reply, link::RejectReason::kBadState, "cannot jog while %s",
           link::stateName(state_).data());
    return false;
  }
  starts = !refresh;
  return true;
}

void MachineBase::takeJog(const link::Command& c, std::int64_t now_ns) {
  jog_axis_ = c.axis;
  jog_velocity_ = c.velocity;
  jog_deadline_ns_ = now_ns + static_cast<std::int64_t>(jog_timeout_ * 1e9);
}

double MachineBase::jogVelocityAt(std::int64_t now_ns) {
  if (now_ns > jog_deadline_ns_) jog_velocity_ = 0.0;  // dead-man: not refreshed
  return jog_velocity_;
}

std::uint32_t MachineBase::generationOf(int client) const {
  return segment_.clients[client].generation.load(std::memory_order_acquire);
}

void MachineBase::claimMotion(int client, std::uint64_t id, MotionKind kind) {
  owner_ = client;
  owner_generation_ = generationOf(client);
  motion_id_ = id;
  motion_result_ = kMotionRunning;
  motion_ = kind;
  enterState(MachineState::kMoving);
}

bool MachineBase::ownerAlive(std::int64_t now_ns) const {
  if (owner_ < 0) return true;
  const link::ClientSlot& slot = segment_.clients[owner_];
  if (slot.generation.load(std::memory_order_acquire) != owner_generation_) return false;
  if (slot.pid.load(std::memory_order_acquire) == 0) return false;
  return now_ns - slot.heartbeat_ns.load(std::memory_order_acquire) <
         static_cast<std::int64_t>(watchdog_timeout_ * 1e9);
}

void MachineBase::finishMotion(std::uint32_t result) {
  if (motion_result_ == kMotionRunning) motion_result_ = result;
  if (result == kMotionDone) ++motions_completed_;
  owner_ = -1;
}

void MachineBase::startStop(bool disable_after, const char* why) {
  if (state_ == MachineState::kStopping) {
    disable_after_stop_ = disable_after_stop_ || disable_after;
    return;
  }
  onAbandon(why);
  stop_.start(setpoint_);
  disable_after_stop_ = disable_after;
  motion_ = MotionKind::kStop;
  if (motion_result_ == kMotionRunning && owner_ >= 0) finishMotion(kMotionStopped);
  owner_ = -1;
  event(link::EventLevel::kInfo, 0, "controlled stop (%s) over %.0f ms", why,
        1e3 * stop_.duration());
  enterState(MachineState::kStopping);
}

trajectory::CartesianSetpoint MachineBase::stepStop() {
  const trajectory::CartesianSetpoint& next = stop_.step(period_);
  if (!stop_.stopped()) return next;
  hold(next.pose);
  if (disable_after_stop_) {
    drives_enabled_ = false;
    motion_ = MotionKind::kNone;
    enterState(MachineState::kDisabled);
  } else {
    enterState(MachineState::kEnabled);
  }
  return setpoint_;
}

trajectory::CartesianSetpoint MachineBase::stopJogAtLimit(const trajectory::CartesianSetpoint& next,
                                                          const char* why) {
  event(link::EventLevel::kWarning, static_cast<std::uint32_t>(link::RejectReason::kUnreachable),
        "jog stopped: %s", why);
  setpoint_ = next;
  startStop(false, "jog limit");
  return stop_.step(period_);
}

trajectory::CartesianSetpoint MachineBase::completeMotion(const archi::Pose& at) {
  finishMotion(kMotionDone);
  hold(at);
  enterState(MachineState::kEnabled);
  return setpoint_;
}

void MachineBase::enterState(MachineState next) {
  if (next == state_) return;
  onStateChange(next);
  event(link::EventLevel::kInfo, 0, "state %s -> %s", link::stateName(state_).data(),
        link::stateName(next).data());
  state_ = next;
}

void MachineBase::fault(const char* format, ...) {
  if (state_ == MachineState::kFault) return;  // keep the first reason
  va_list args;
  va_start(args, format);
  std::vsnprintf(fault_text_, sizeof fault_text_, format, args);
  va_end(args);
  drives_enabled_ = false;
  if (owner_ >= 0 || motion_result_ == kMotionRunning) finishMotion(kMotionFaulted);
  motion_ = MotionKind::kNone;
  event(link::EventLevel::kError, 0, "fault: %s", fault_text_);
  onAbandon(fault_text_);
  enterState(MachineState::kFault);
}

void MachineBase::event(link::EventLevel level, std::uint32_t code, const char* format, ...) {
  event_.cycle = cycle_;
  event_.time = time();
  event_.level = level;
  event_.code = code;
  va_list args;
  va_start(args, format);
  std::vsnprintf(event_.text, sizeof event_.text, format, args);
  va_end(args);
  segment_.events.publish(event_);
}

void MachineBase::fillTelemetry(link::TelemetrySample& s, const CycleTiming& timing) const {
  s.cycle = cycle_;
  s.time = time();
  s.state = static_cast<std::uint32_t>(state_);
  s.motion = static_cast<std::uint32_t>(motion_);
  s.wake_latency_us = timing.wake_latency_us;
  s.compute_us = timing.compute_us;
}

void MachineBase::fillStatus(link::Status& st, std::int64_t now_ns,
                             const CycleTiming& timing) const {
  st.cycle = cycle_;
  st.time = time();
  st.rt_heartbeat_ns = now_ns;
  st.state = state_;
  st.motion = motion_;
  st.motion_owner = owner_;
  st.wake_latency = timing.wake_latency;
  st.compute = timing.compute;
  st.overruns = timing.overruns;
  st.motions_completed = motions_completed_;
  st.last_motion_id = motion_id_;
  st.last_motion_result = motion_result_;
  std::snprintf(st.fault, sizeof st.fault, "%s", fault_text_);
}

}  // namespace nacelle::machine
