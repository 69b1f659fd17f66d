// SPDX-License-Identifier: GPL-3.0-or-later
#include "machine/machine_base.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "link/link_names.hpp"
#include "link/link_text.hpp"
#include "link/segment_guard.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::machine {
namespace {

constexpr int kCommandsPerClientPerCycle = 4;
/// ns a client's heartbeat may lead our clock (clock reads on two CPUs) and still count.
constexpr std::int64_t kFutureHeartbeat = 10'000'000;

/// The drive number (from 1) of the lowest bit of `mask`.
int firstOf(std::uint32_t mask) {
  for (int i = 0; i < 32; ++i)
    if ((mask & (1u << i)) != 0) return i + 1;
  return 0;
}

}  // namespace

MachineBase::MachineBase(link::Segment& segment, double period, double watchdog_timeout,
                         double jog_timeout, const planar::Pose& stop_deceleration)
    : segment_(segment),
      period_(period),
      watchdog_timeout_(watchdog_timeout),
      stop_(stop_deceleration),
      jog_timeout_(jog_timeout),
      estop_requests_seen_(segment.header.estop_requests.load(std::memory_order_acquire)),
      header_{segment.header.magic.load(std::memory_order_acquire),
              segment.header.abi_version,
              segment.header.layout_size,
              {},
              segment.header.host_pid,
              segment.header.period_ns,
              segment.header.rt_pid,
              segment.header.telemetry_slots} {
  std::memcpy(header_.robot_name, segment.header.robot_name, sizeof header_.robot_name);
  const std::string_view robot = link::nameOf(header_.robot_name);
  if (!robot.empty())
    std::snprintf(robot_tag_, sizeof robot_tag_, " (%.*s)", static_cast<int>(robot.size()),
                  robot.data());
}

void MachineBase::checkHeader() {
  link::SegmentHeader& h = segment_.header;
  if (h.magic.load(std::memory_order_acquire) == header_.magic &&
      h.abi_version == header_.abi_version && h.layout_size == header_.layout_size &&
      h.host_pid == header_.host_pid && h.period_ns == header_.period_ns &&
      h.rt_pid == header_.rt_pid && h.telemetry_slots == header_.telemetry_slots &&
      std::memcmp(h.robot_name, header_.robot_name, sizeof h.robot_name) == 0)
    return;
  std::memcpy(h.robot_name, header_.robot_name, sizeof h.robot_name);
  h.abi_version = header_.abi_version;
  h.layout_size = header_.layout_size;
  h.host_pid = header_.host_pid;
  h.period_ns = header_.period_ns;
  h.rt_pid = header_.rt_pid;
  h.telemetry_slots = header_.telemetry_slots;
  h.magic.store(header_.magic, std::memory_order_release);
  header_repairs_.fetch_add(1, std::memory_order_relaxed);
  event(link::EventLevel::kError, 0,
        "segment header overwritten by another process: restored; robot stopped");
  if (state_ == MachineState::kMoving) startStop(false, "segment header overwritten");
}

void MachineBase::keepChannelTable() {
  const link::ChannelTable* tables[2] = {&segment_.channels, &segment_.report_channels};
  for (int i = 0; i < 2; ++i) {
    kept_tables_[i].count = tables[i]->count.load(std::memory_order_acquire);
    std::memcpy(kept_tables_[i].channels, tables[i]->channels, sizeof kept_tables_[i].channels);
  }
  channels_kept_ = true;
}

void MachineBase::checkChannelTable() {
  link::ChannelTable* tables[2] = {&segment_.channels, &segment_.report_channels};
  const char* names[2] = {"telemetry channel table", "experiment report table"};
  for (int i = 0; i < 2; ++i) {
    link::ChannelTable& t = *tables[i];
    const KeptTable& kept = kept_tables_[i];
    if (t.count.load(std::memory_order_acquire) == kept.count &&
        std::memcmp(t.channels, kept.channels, sizeof kept.channels) == 0)
      continue;
    t.count.store(0, std::memory_order_release);  // a reader meanwhile reads none, not half
    std::memcpy(t.channels, kept.channels, sizeof kept.channels);
    t.count.store(kept.count, std::memory_order_release);
    event(link::EventLevel::kError, 0, "%s overwritten by another process: restored", names[i]);
  }
}

void MachineBase::watchSegmentFile(int guard_handle) {
  segment_guard_ = guard_handle;
  segment_repairs_seen_ = link::guardRepairs(guard_handle);
}

void MachineBase::checkSegmentFile() {
  if (segment_guard_ < 0) return;
  const std::uint64_t repairs = link::guardRepairs(segment_guard_);
  if (repairs == segment_repairs_seen_) return;
  segment_repairs_seen_ = repairs;
  safetyEvent(link::EventLevel::kError,
              "E-STOP: the segment's file was truncated by another process: its size is "
              "restored, what it held (client slots, e-stop word, rings) was lost");
  // The word's zeroed count is part of the same loss, not another press.
  estop_requests_seen_ = segment_.header.estop_requests.load(std::memory_order_acquire);
  disable_requests_seen_ = segment_.header.disable_requests.load(std::memory_order_acquire);
  engageEstop(0, kSegmentTruncated);
}

void MachineBase::beginCycle(std::int64_t now_ns) {
  if (first_cycle_ns_ < 0) first_cycle_ns_ = now_ns;
  now_ns_ = now_ns;
  advance_ =
      clock_ == Clock::kWallClock && previous_now_ns_ >= 0
          ? std::clamp(1e-9 * static_cast<double>(now_ns - previous_now_ns_), 0.0, kMaxAdvance)
          : period_;
  previous_now_ns_ = now_ns;
  if (time() >= event_window_end_) rollEventWindow();
  checkSegmentFile();  // first: a lost file is an e-stop, and it zeroed the words below
  readEstopWord();     // then: nothing a client queued can delay it
  readDisableWord();
  checkHeader();
  if (channels_kept_ && time() >= channel_check_time_) {
    channel_check_time_ = time() + 1.0;
    checkChannelTable();
  }
  if (stall_ns_ > 0) {
    if (drives_enabled_)
      fault("the control thread stalled for %.1f ms (%.0f periods) with the drives on",
            1e-6 * static_cast<double>(stall_ns_),
            static_cast<double>(stall_ns_) / (1e9 * period_));
    stall_ns_ = 0;
  }
  if (shutdown_) {
    shutdown_ = false;
    if (orphaned_)
      safetyEvent(link::EventLevel::kError,
                  "the process that hosts this machine is gone: controlled stop, drives off; "
                  "no enable until it is started again");
    if (enabling_) {  // nothing moved yet: the enables simply drop
      enabling_ = false;
      drives_enabled_ = false;
      enterState(MachineState::kDisabled);
    }
    if (drives_enabled_) startStop(true, orphaned_ ? "its host is gone" : "shutting down");
  }
  drainCommands(now_ns);
  if (amplifier_reset_pending_) advanceAmplifierReset();
  if (enable_reply_pending_ && !enabling_) advanceEnableReply();
  if (state_ == MachineState::kMoving && !ownerAlive(now_ns)) {
    event(link::EventLevel::kWarning, 0, "watchdog: client %d silent for over %.0f ms, stopping",
          owner_, 1e3 * watchdog_timeout_);
    startStop(false, "watchdog");
  }
}

void MachineBase::queueReply(int client, const link::Reply& reply) {
  if (queued_count_ == kMaxQueuedReplies) flushReplies();  // never lost, at worst early
  queued_[queued_count_++] = QueuedReply{client, reply};
}

void MachineBase::beginPendingCheck(int client, std::uint64_t id, const planar::Pose& from,
                                    bool reply) {
  pending_check_ = PendingCheck{client, generationOf(client), id, reply, from};
  if (reply) deferReply();
}

bool MachineBase::pendingCheckGoesOn(std::int64_t now_ns) {
  if (!checkPending()) return false;
  if (clientAlive(pending_check_.client, pending_check_.generation, now_ns)) return true;
  cancelPendingCheck("its client went away while it was checked");
  return false;
}

link::Reply MachineBase::checkedReply(const planar::Pose& hold) {
  link::Reply reply{};
  reply.command_id = pending_check_.id;
  reply.cycle = cycle_;
  reply.status = link::ReplyStatus::kAccepted;
  if (state_ != MachineState::kEnabled || hold != pending_check_.from)
    reject(reply, link::RejectReason::kBadState,
           "the machine changed while the move was checked (%s)", link::stateName(state_).data());
  return reply;
}

void MachineBase::answerPendingCheck(link::Reply& reply) {
  const PendingCheck check = pending_check_;
  pending_check_.client = -1;
  if (check.client < 0) return;
  if (!check.reply) {  // a comparison's own move: nobody waits for this reply
    if (reply.status == link::ReplyStatus::kRejected) onUnansweredRefusal(reply.text);
    return;
  }
  if (reply.status == link::ReplyStatus::kRejected)
    event(link::EventLevel::kWarning, static_cast<std::uint32_t>(reply.reason),
          "client %d: move rejected: %s", check.client, reply.text);
  // The client may have gone while its move was checked; its successor must not get the reply.
  if (generationOf(check.client) == check.generation) queueReply(check.client, reply);
}

void MachineBase::cancelPendingCheck(const char* why) {
  if (!checkPending()) return;
  link::Reply reply{};
  reply.command_id = pending_check_.id;
  reject(reply, link::RejectReason::kBadState, "move cancelled before it started: %s", why);
  answerPendingCheck(reply);
}

void MachineBase::flushReplies() {
  for (int i = 0; i < queued_count_; ++i)  // a client that does not read its replies loses them
    segment_.clients[queued_[i].client].replies.push(queued_[i].reply);
  queued_count_ = 0;
}

void MachineBase::setEstopChain(bool closed) {
  if (!closed && !estop_chain_open_) {
    safetyEvent(link::EventLevel::kWarning, "E-STOP: the e-stop chain opened (estop-ok FALSE)");
    engageEstop(0, kEstopChain);
    std::snprintf(fault_text_, sizeof fault_text_, "e-stop chain opened (estop-ok FALSE)");
  } else if (closed && estop_chain_open_) {
    event(link::EventLevel::kInfo, 0, "the e-stop chain is closed again: reset to leave E-STOP");
  }
  estop_chain_open_ = !closed;
}

void MachineBase::superviseAmplifiers(std::uint32_t ready, std::uint32_t faulted,
                                      std::int64_t now_ns) {
  amplifiers_ready_ = ready & all_amplifiers_;
  const std::uint32_t newly_faulted = faulted & all_amplifiers_ & ~amplifiers_faulted_;
  amplifiers_faulted_ = faulted & all_amplifiers_;
  if (drives_enabled_ && newly_faulted != 0) {
    fault_drives_ = newly_faulted;
    fault("%s %d: amplifier fault", amplifier_noun_, firstOf(newly_faulted));
    return;
  }
  const std::uint32_t missing = all_amplifiers_ & ~amplifiers_ready_;
  if (enabling_) {
    if (missing == 0) {
      enabling_ = false;
      enterState(MachineState::kEnabled);
    } else if (now_ns > enable_deadline_ns_) {
      fault_drives_ = missing;
      fault("%s %d did not become ready within %.0f ms", amplifier_noun_, firstOf(missing),
            1e-6 * static_cast<double>(ready_timeout_ns_));
    }
  } else if (drives_enabled_ && missing != 0) {
    fault_drives_ = missing;
    fault("%s %d: its amplifier is no longer ready", amplifier_noun_, firstOf(missing));
  }
}

void MachineBase::superviseLimitSwitches(std::uint32_t min_open, std::uint32_t max_open) {
  const std::uint32_t newly_min = min_open & ~switch_min_open_;
  const std::uint32_t newly_max = max_open & ~switch_max_open_;
  switch_min_open_ = min_open & all_amplifiers_;
  switch_max_open_ = max_open & all_amplifiers_;
  if (!drives_enabled_ || ((newly_min | newly_max) & all_amplifiers_) == 0) return;
  fault_drives_ = (newly_min | newly_max) & all_amplifiers_;
  const bool max_end = (newly_max & all_amplifiers_) != 0;
  fault("%s %d: its %s-end limit switch opened", amplifier_noun_,
        firstOf(max_end ? newly_max : newly_min), max_end ? "max" : "min");
}

bool MachineBase::switchesAllowEnable(bool recovery, link::Reply& reply) {
  if (limitSwitchesOpen() == 0 || recovery) return true;
  const bool max_end = switch_max_open_ != 0;
  reject(reply, link::RejectReason::kLimit,
         "%s %d's %s-end limit switch is open: enable in limit recovery to jog away from it",
         amplifier_noun_, firstOf(max_end ? switch_max_open_ : switch_min_open_),
         max_end ? "max" : "min");
  return false;
}

bool MachineBase::headsIntoOpenSwitch(const double* velocity, int count, char* why,
                                      std::size_t size) const {
  for (int i = 0; i < count; ++i) {
    const bool into_max = (switch_max_open_ & (1u << i)) != 0 && velocity[i] > 0.0;
    const bool into_min = (switch_min_open_ & (1u << i)) != 0 && velocity[i] < 0.0;
    if (!into_max && !into_min) continue;
    std::snprintf(why, size, "%s %d's %s-end limit switch is open: only jogs away from it",
                  amplifier_noun_, i + 1, into_max ? "max" : "min");
    return true;
  }
  return false;
}

bool MachineBase::keepFinite(double* values, double* last_good, int count, const char* what) {
  std::uint32_t bad = 0;
  for (int i = 0; i < count; ++i) {
    if (std::isfinite(values[i])) {
      last_good[i] = values[i];
    } else {
      bad |= 1u << i;
      values[i] = last_good[i];
    }
  }
  if (bad == 0) return true;
  if (state_ != MachineState::kFault) {
    fault_drives_ = bad;
    fault("%s %d: its %s feedback is not finite", amplifier_noun_, firstOf(bad), what);
  }
  return false;
}

void MachineBase::readEstopWord() {
  const std::uint64_t requests = segment_.header.estop_requests.load(std::memory_order_acquire);
  if (requests == estop_requests_seen_) return;
  estop_requests_seen_ = requests;
  engageEstop(segment_.header.estop_pid.load(std::memory_order_acquire), kEstopWord);
}

void MachineBase::readDisableWord() {
  const std::uint64_t requests = segment_.header.disable_requests.load(std::memory_order_acquire);
  if (requests == disable_requests_seen_) return;
  disable_requests_seen_ = requests;
  const std::int32_t pid = segment_.header.disable_pid.load(std::memory_order_acquire);
  if (!drives_enabled_ && !enabling_) return;
  event(link::EventLevel::kWarning, 0, "disable requested by pid %d (disable word)", pid);
  if (enabling_) {
    enabling_ = false;
    drives_enabled_ = false;
    enterState(MachineState::kDisabled);
  } else if (state_ == MachineState::kEnabled) {
    drives_enabled_ = false;
    motion_ = MotionKind::kNone;
    enterState(MachineState::kDisabled);
  } else if (state_ == MachineState::kMoving || state_ == MachineState::kStopping) {
    startStop(true, "disable requested");
  }
}

void MachineBase::engageEstop(std::int32_t pid, int slot) {
  // The press that latches it is never limited; presses while latched are (a flood of them
  // must not push the first out of the log).
  const bool latching = state_ != MachineState::kEstop;
  // One press of an operator's button reaches here twice (the console's guard sends it on the
  // press, the button on its release): the same process again within half a second is the same
  // press, acted on and not logged as another.
  const bool same_press = !latching && pid == estop_pid_ && now_ns_ - estop_ns_ < 500'000'000;
  if (slot >= 0 && latching)
    safetyEvent(link::EventLevel::kWarning, "E-STOP pressed by pid %d (client slot %d)", pid, slot);
  else if (slot >= 0 && !same_press)
    event(link::EventLevel::kWarning, 0, "E-STOP pressed again by pid %d (client slot %d)", pid,
          slot);
  else if (slot == kEstopWord && latching)
    safetyEvent(link::EventLevel::kWarning, "E-STOP pressed by pid %d (e-stop word)", pid);
  else if (slot == kEstopWord && !same_press)
    event(link::EventLevel::kWarning, 0, "E-STOP pressed again by pid %d (e-stop word)", pid);
  if (state_ != MachineState::kEstop) estop_ns_ = now_ns_;
  estop_pid_ = pid;
  estop_slot_ = slot < 0 ? -1 : slot;
  estop_source_ = slot >= 0             ? link::EstopSource::kClientSlot
                  : slot == kEstopWord  ? link::EstopSource::kEstopWord
                  : slot == kEstopChain ? link::EstopSource::kEstopChain
                                        : link::EstopSource::kSegmentTruncated;
  if (enabling_) {  // nothing moved yet: the enables simply drop
    enabling_ = false;
    drives_enabled_ = false;
  }
  if (drives_enabled_) {
    if (state_ != MachineState::kStopping && state_ != MachineState::kEstop) beginStop("e-stop");
    disable_after_stop_ = true;
  }
  enterState(MachineState::kEstop);
}

void MachineBase::drainCommands(std::int64_t now_ns) {
  for (int client = 0; client < static_cast<int>(link::kClientSlots); ++client) {
    link::ClientSlot& slot = segment_.clients[client];
    const std::uint32_t generation = slot.generation.load(std::memory_order_acquire);
    // A slot no client has claimed (generation 0) or holds (pid 0) has no commands: whatever
    // its ring holds was written by something else.
    if (generation == 0 || slot.pid.load(std::memory_order_acquire) == 0) continue;
    link::Command command;
    bool scribbled = false;
    for (int n = 0; n < kCommandsPerClientPerCycle && slot.commands.pop(command, scribbled); ++n) {
      // A command of a previous owner of this slot: that client is gone, drop it unanswered.
      if ((command.id >> 32) != generation) continue;
      reply_ = link::Reply{};
      reply_.command_id = command.id;
      reply_.cycle = cycle_;
      reply_.status = link::ReplyStatus::kAccepted;
      reply_deferred_ = false;
      if (!executeCommon(client, command, reply_)) dispatch(client, command, now_ns, reply_);
      if (reply_deferred_) continue;  // answered when its check ends
      if (reply_.status == link::ReplyStatus::kRejected)
        event(link::EventLevel::kWarning, static_cast<std::uint32_t>(reply_.reason),
              "client %d: command %u rejected: %s", client, static_cast<unsigned>(command.type),
              reply_.text);
      queueReply(client, reply_);
    }
    if (scribbled)
      event(link::EventLevel::kWarning, 0,
            "client %d: its command ring's indices were overwritten by another process: emptied",
            client);
  }
}

bool MachineBase::executeCommon(int client, const link::Command& c, link::Reply& reply) {
  switch (c.type) {
    case link::CommandType::kEnable:
    case link::CommandType::kEnableRecovery:
      onEnableCommand(client, c, reply);
      return true;
    case link::CommandType::kDisable:
      onDisableCommand();
      return true;
    case link::CommandType::kEstop:
      engageEstop(segment_.clients[client].pid.load(std::memory_order_acquire), client);
      return true;
    case link::CommandType::kReset:
      onResetCommand(client, reply);
      return true;
    case link::CommandType::kAbort:
      // A program's Pause is a stop on the path too, and says so in the log.
      if (state_ == MachineState::kMoving) startStop(false, c.flags == 1 ? "pause" : "abort");
      return true;
    case link::CommandType::kCommissioning:
      onCommissioningCommand(c, reply);
      return true;
    case link::CommandType::kHome:
      onHomeCommand(client, c, reply);
      return true;
    default:
      return false;
  }
}

void MachineBase::dispatch(int client, const link::Command& c, std::int64_t now_ns,
                           link::Reply& reply) {
  using link::CommandType;
  switch (c.type) {
    case CommandType::kEnable:
    case CommandType::kDisable:
    case CommandType::kEstop:
    case CommandType::kReset:
    case CommandType::kAbort:
    case CommandType::kEnableRecovery:
    case CommandType::kCommissioning:
    case CommandType::kHome:
      return;  // executeCommon's
    case CommandType::kJog:
      return onJog(client, c, now_ns, reply);
    case CommandType::kJogStep:
      return admitHomed(reply) && admitMove(reply) ? onJogStep(client, c, reply) : void();
    case CommandType::kMoveTo:
      return admitHomed(reply) && admitOutsideCommissioning(reply) && admitMove(reply)
                 ? onMoveTo(client, c, reply)
                 : void();
    case CommandType::kRunPreset:
      return admitHomed(reply) && admitOutsideCommissioning(reply) && admitMove(reply)
                 ? onRunPreset(client, c, link::nameOf(c.name), reply)
                 : void();
    case CommandType::kSetGains:
      return onSetGains(c, reply);
    case CommandType::kRunExperiment:
      return admitHomed(reply) && admitOutsideCommissioning(reply)
                 ? onRunExperiment(client, c, link::nameOf(c.name), reply)
                 : void();
    case CommandType::kSetSettings:
      return admitSettings(c, reply) ? onSetSettings(c, reply) : void();
    case CommandType::kExcitationSeries:
      return onExcitationSeries(client, c, reply);
    case CommandType::kExcite:
      return admitHomed(reply) && admitOutsideCommissioning(reply) && admitMove(reply)
                 ? onExciteCommand(client, c, reply)
                 : void();
  }
  reject(reply, link::RejectReason::kUnknownCommand, "unknown command type %u",
         static_cast<unsigned>(c.type));
}

bool MachineBase::gainsInRange(const link::Command& c, double f_min, double f_max, double zeta_min,
                               double zeta_max, double rate, link::Reply& reply) {
  if (!std::isfinite(c.gains[0]) || !std::isfinite(c.gains[1])) {
    reject(reply, link::RejectReason::kNotFinite, "gains are not finite");
    return false;
  }
  const double f_top = std::min(f_max, rate / 10.0);
  if (c.gains[0] >= f_min && c.gains[0] <= f_top && c.gains[1] >= zeta_min &&
      c.gains[1] <= zeta_max)
    return true;
  reject(reply, link::RejectReason::kOutOfRange,
         "gains %.2f Hz, zeta %.2f: expected %.0f to %.0f Hz and zeta %.1f to %.1f", c.gains[0],
         c.gains[1], f_min, f_top, zeta_min, zeta_max);
  return false;
}

bool MachineBase::admitGains(const link::Command& c, double f_min, double f_max, double zeta_min,
                             double zeta_max, double rate, bool busy, link::Reply& reply) {
  if (!gainsInRange(c, f_min, f_max, zeta_min, zeta_max, rate, reply)) return false;
  if (busy) {
    reject(reply, link::RejectReason::kBadState,
           "gains change only at rest (now %s): wait for the motion to end",
           link::stateName(state()).data());
    return false;
  }
  event(link::EventLevel::kInfo, 0, "gains %.1f Hz, zeta %.2f", c.gains[0], c.gains[1]);
  return true;
}

bool MachineBase::noCheckPending(link::Reply& reply) {
  if (!checkPending()) return true;
  reject(reply, link::RejectReason::kBadState, "another move (client %d) is being checked",
         pendingCheck().client);
  return false;
}

std::uint32_t MachineBase::excitationPeriod(bool running, double time, double period,
                                            int periods) const {
  if (!running || motion() != link::MotionKind::kTrajectory) return 0u;
  return static_cast<std::uint32_t>(
      std::clamp(static_cast<int>(std::floor(time / period)) + 1, 1, periods));
}

bool MachineBase::moveTimingOk(const link::Command& c, double min_duration, double max_duration,
                               link::Reply& reply) {
  if (!std::isfinite(c.pose[0]) || !std::isfinite(c.pose[1]) || !std::isfinite(c.pose[2]) ||
      !std::isfinite(c.duration)) {
    reject(reply, link::RejectReason::kNotFinite, "move pose or duration is not finite");
    return false;
  }
  if (!(c.duration >= min_duration) || c.duration > max_duration) {
    reject(reply, link::RejectReason::kOutOfRange, "move duration %.3g s: expected %.3f to %.0f s",
           c.duration, min_duration, max_duration);
    return false;
  }
  if (c.profile < 0 || c.profile > 2) {
    reject(reply, link::RejectReason::kOutOfRange,
           "profile %d: expected 0 (sine-ramp), 1 (cycloidal), 2 (quintic)", c.profile);
    return false;
  }
  return true;
}

bool MachineBase::jogStepDuration(const link::Command& c, double max_duration, const char* unit,
                                  double& duration, link::Reply& reply) {
  duration =
      std::max(0.05, trajectory::kQuinticPeakToMeanSpeed * std::abs(c.step) / std::abs(c.velocity));
  // A step at a vanishing speed would take longer than any move may (1e-300 m/s: 1e298 s).
  if (duration <= max_duration) return true;
  reject(reply, link::RejectReason::kOutOfRange,
         "jog step %.4f %s at %.3g %s/s: it would take %.3g s, more than %.0f s", c.step, unit,
         c.velocity, unit, duration, max_duration);
  return false;
}

bool MachineBase::declaresSetting(std::string_view name) const {
  const KeptTable& table = kept_tables_[0];
  const std::uint32_t count = std::min(table.count, link::kMaxChannels);
  for (std::uint32_t i = 0; i < count; ++i)
    if (table.channels[i].kind == link::ChannelKind::kSetting &&
        link::nameOf(table.channels[i].name) == name)
      return true;
  return false;
}

bool MachineBase::admitSettings(const link::Command& c, link::Reply& reply) {
  if (c.setting_count < 1 || c.setting_count > link::kMaxCommandSettings) {
    reject(reply, link::RejectReason::kOutOfRange, "%u settings: expected 1 to %u", c.setting_count,
           link::kMaxCommandSettings);
    return false;
  }
  for (std::uint32_t i = 0; i < c.setting_count; ++i) {
    const std::string_view name = link::nameOf(c.settings[i].name);
    if (!channels_kept_ || !declaresSetting(name)) {
      reject(reply, link::RejectReason::kUnsupported, "this robot%s has no setting '%.*s'",
             robot_tag_, static_cast<int>(name.size()), name.data());
      return false;
    }
    for (std::uint32_t j = 0; j < i; ++j)
      if (link::nameOf(c.settings[j].name) == name) {
        reject(reply, link::RejectReason::kOutOfRange, "setting '%.*s' given twice",
               static_cast<int>(name.size()), name.data());
        return false;
      }
    if (!std::isfinite(c.settings[i].value)) {
      reject(reply, link::RejectReason::kNotFinite, "setting '%.*s' is not finite",
             static_cast<int>(name.size()), name.data());
      return false;
    }
  }
  if (!std::isfinite(c.duration)) {
    reject(reply, link::RejectReason::kNotFinite, "the settings' blend time is not finite");
    return false;
  }
  return true;
}

void MachineBase::onExcitationSeries(int client, const link::Command& c, link::Reply& reply) {
  const int coordinates = excitationCoordinates();
  if (coordinates == 0)
    return reject(reply, link::RejectReason::kUnsupported, "this robot runs no excitation");
  if (c.axis < 0 || c.axis >= coordinates)
    return reject(reply, link::RejectReason::kOutOfRange,
                  "excitation coordinate %d: expected 0 to %d", c.axis, coordinates - 1);
  if (c.count < 1 || c.count > link::kMaxExcitationHarmonics)
    return reject(reply, link::RejectReason::kOutOfRange,
                  "excitation harmonics %d: expected 1 to %d", c.count,
                  link::kMaxExcitationHarmonics);
  for (int h = 0; h < c.count; ++h)
    if (!std::isfinite(c.series[0][h]) || !std::isfinite(c.series[1][h]))
      return reject(reply, link::RejectReason::kNotFinite,
                    "excitation coordinate %d: harmonic %d is not finite", c.axis, h + 1);
  // A series from another client, or of another length, starts the excitation afresh: no
  // excitation is ever made of two clients' rows.
  if (upload_.client != client || upload_.generation != generationOf(client) ||
      upload_.harmonics != c.count) {
    upload_.client = client;
    upload_.generation = generationOf(client);
    upload_.harmonics = c.count;
    upload_.coordinates_sent = 0;
    upload_.a.setZero(coordinates, c.count);
    upload_.b.setZero(coordinates, c.count);
  }
  for (int h = 0; h < c.count; ++h) {
    upload_.a(c.axis, h) = c.series[0][h];
    upload_.b(c.axis, h) = c.series[1][h];
  }
  upload_.coordinates_sent |= 1u << c.axis;
}

void MachineBase::onExciteCommand(int client, const link::Command& c, link::Reply& reply) {
  const int coordinates = excitationCoordinates();
  if (coordinates == 0)
    return reject(reply, link::RejectReason::kUnsupported, "this robot runs no excitation");
  const std::uint32_t all = (1u << coordinates) - 1u;
  if (upload_.client != client || upload_.generation != generationOf(client) ||
      upload_.coordinates_sent != all)
    return reject(reply, link::RejectReason::kBadState,
                  "send every coordinate's series (kExcitationSeries) before the excitation");
  if (c.profile != upload_.harmonics)
    return reject(reply, link::RejectReason::kOutOfRange,
                  "excitation of %d harmonics, but the series sent have %d", c.profile,
                  upload_.harmonics);
  if (!std::isfinite(c.pose[0]) || !std::isfinite(c.pose[1]) || !std::isfinite(c.pose[2]) ||
      !std::isfinite(c.duration))
    return reject(reply, link::RejectReason::kNotFinite,
                  "excitation start or period is not finite");
  if (const char* problem = trajectory::seriesProblem(upload_.a, upload_.b, c.duration, c.count))
    return reject(reply, link::RejectReason::kOutOfRange, "excitation: %s", problem);
  onExcite(client, c, upload_.a, upload_.b, reply);
}

void MachineBase::onEnableCommand(int client, const link::Command& c, link::Reply& reply) {
  if (orphaned_) {
    reject(reply, link::RejectReason::kBadState,
           "the process that hosts this machine (nacelle-hal) is gone: start nacelle-hal again");
    return;
  }
  if (state_ == MachineState::kEstop) {
    // Its source, as the status names it (the chain has no pid: "pressed by pid 0" before).
    if (estop_source_ == link::EstopSource::kEstopChain)
      reject(reply, link::RejectReason::kBadState,
             "E-STOP latched by the e-stop chain (estop-ok): reset first");
    else if (estop_source_ == link::EstopSource::kSegmentTruncated)
      reject(reply, link::RejectReason::kBadState,
             "E-STOP latched: the segment's file was truncated: reset first");
    else
      reject(reply, link::RejectReason::kBadState,
             "E-STOP latched (pressed by pid %d): reset first", estop_pid_);
    return;
  }
  if (state_ == MachineState::kFault) {
    reject(reply, link::RejectReason::kBadState, "in fault (%s): reset first", fault_text_);
    return;
  }
  if (state_ != MachineState::kDisabled) return;  // already enabled: nothing to do
  if (!canEnable(c.type == link::CommandType::kEnableRecovery, reply)) return;
  if (enabling_) return;  // already waiting for the amplifiers
  if ((amplifiers_faulted_ & all_amplifiers_) != 0) {
    reject(reply, link::RejectReason::kBadState,
           "%s %d reports an amplifier fault: clear it at the amplifier first", amplifier_noun_,
           firstOf(amplifiers_faulted_ & all_amplifiers_));
    return;
  }
  hold(estimatePose());
  drives_enabled_ = true;  // the amplifiers' enables go out in this cycle's write
  if ((amplifiers_ready_ & all_amplifiers_) == all_amplifiers_) {
    enterState(MachineState::kEnabled);
  } else {
    enabling_ = true;
    enable_deadline_ns_ = now_ns_ + ready_timeout_ns_;
    event(link::EventLevel::kInfo, 0, "enabling: waiting for the amplifiers to be ready");
    // Answered when the amplifiers have answered: "enabled" only once it is.
    enable_reply_pending_ = true;
    enable_reply_client_ = client;
    enable_reply_generation_ = generationOf(client);
    enable_reply_ = reply;
    reply_deferred_ = true;
  }
}

void MachineBase::setCommissioning(double share) {
  if (share > 0.0 && share <= 1.0) {
    commissioning_share_ = share;
    commissioning_ = share;
  }
}

bool MachineBase::admitHomed(link::Reply& reply) {
  if (homed_) return true;
  if (homing_method_ == link::HomingMethod::kSwitches)
    reject(reply, link::RejectReason::kBadState,
           "not homed: enable and home on the switches (nacelle-ctl home --switches); until "
           "then slow drive jogs only");
  else
    reject(reply, link::RejectReason::kBadState,
           "not homed: put the robot at its reference pose and home it (nacelle-ctl home); "
           "until then slow drive jogs only");
  return false;
}

void MachineBase::onHomeCommand(int client, const link::Command& c, link::Reply& reply) {
  if (!needs_homing_) {
    reject(reply, link::RejectReason::kUnsupported,
           "this robot's positions are absolute (hardware.homing: absolute): no homing");
    return;
  }
  if (c.flags == 1) {  // by switches: a motion, enabled and at rest
    if (state_ != MachineState::kEnabled) {
      reject(reply, link::RejectReason::kBadState,
             "switch homing needs the drives enabled, at rest");
      return;
    }
    startSwitchHoming(client, c.id, reply);
    return;
  }
  if (state_ != MachineState::kDisabled || enabling_) {
    reject(reply, link::RejectReason::kBadState,
           "home with the drives off (the robot at rest at its fixture), not while %s",
           link::stateName(state_).data());
    return;
  }
  for (const double v : c.pose)
    if (!std::isfinite(v)) {
      reject(reply, link::RejectReason::kNotFinite, "home pose is not finite");
      return;
    }
  char why[link::kTextSize];
  if (!homeAt(c.pose, why, sizeof why)) {
    reject(reply, link::RejectReason::kUnreachable, "cannot home there: %s", why);
    return;
  }
  homed_ = true;
  initialised_ = false;  // re-estimate from the homed positions
  // The reply says what homing did; the text fits (homeAt writes under 110 characters).
  std::memcpy(reply.text, why, sizeof reply.text);
  reply.text[sizeof reply.text - 1] = '\0';
  event(link::EventLevel::kInfo, 0, "homed by reference pose: %s", why);
}

bool MachineBase::admitOutsideCommissioning(link::Reply& reply) {
  if (commissioning_ <= 0.0) return true;
  reject(reply, link::RejectReason::kBadState,
         "commissioning mode (%.0f %% of the force and speed limits): jogs only; leave it for "
         "moves",
         100.0 * commissioning_);
  return false;
}

void MachineBase::onCommissioningCommand(const link::Command& c, link::Reply& reply) {
  const bool enter = c.flags != 0;
  if (state_ == MachineState::kMoving || state_ == MachineState::kStopping) {
    reject(reply, link::RejectReason::kBadState, "%s commissioning mode only at rest",
           enter ? "enter" : "leave");
    return;
  }
  if (enter == (commissioning_ > 0.0)) return;  // already so
  commissioning_ = enter ? commissioning_share_ : 0.0;
  if (enter)
    event(link::EventLevel::kWarning, 0,
          "commissioning mode: force limit and jog speeds at %.0f %%, no moves",
          100.0 * commissioning_);
  else
    event(link::EventLevel::kWarning, 0, "commissioning mode left: full force and speed limits");
}

void MachineBase::onDisableCommand() {
  if (enabling_) {
    enabling_ = false;
    drives_enabled_ = false;
  } else if (state_ == MachineState::kEnabled) {
    drives_enabled_ = false;
    motion_ = MotionKind::kNone;
    enterState(MachineState::kDisabled);
  } else if (state_ == MachineState::kMoving || state_ == MachineState::kStopping) {
    startStop(true, "disable requested while moving");
  }
}

void MachineBase::onResetCommand(int client, link::Reply& reply) {
  if (state_ == MachineState::kEstop && drives_enabled_) {
    reject(reply, link::RejectReason::kBadState,
           "the e-stop's controlled stop is still running: reset once the drives are off");
    return;
  }
  if (estop_chain_open_) {
    reject(reply, link::RejectReason::kBadState,
           "the e-stop chain is open (estop-ok FALSE): close it first");
    return;
  }
  if ((state_ == MachineState::kFault || state_ == MachineState::kEstop) &&
      (amplifiers_faulted_ & all_amplifiers_) != 0) {
    if (amplifier_reset_pending_) {
      reject(reply, link::RejectReason::kBadState,
             "the amplifiers' fault reset is under way (client %d)", amplifier_reset_client_);
      return;
    }
    // Amplifiers latch their faults: a reset pulse clears them if their cause is gone;
    // the reply waits for them (deferred), at most kAmplifierResetWaitNs.
    if (pulseAmplifierReset()) {
      amplifier_reset_pending_ = true;
      amplifier_reset_client_ = client;
      amplifier_reset_generation_ = generationOf(client);
      amplifier_reset_deadline_ns_ = now_ns_ + kAmplifierResetWaitNs;
      amplifier_reset_reply_ = reply;
      reply_deferred_ = true;
      event(link::EventLevel::kInfo, 0, "reset: pulsing the amplifiers' fault reset");
      return;
    }
    reject(reply, link::RejectReason::kBadState,
           "%s %d still reports an amplifier fault: clear it at the amplifier first",
           amplifier_noun_, firstOf(amplifiers_faulted_ & all_amplifiers_));
    return;
  }
  completeReset(client);
}

void MachineBase::completeReset(int client) {
  if (state_ != MachineState::kFault && state_ != MachineState::kEstop) return;
  if (state_ == MachineState::kEstop)
    event(link::EventLevel::kInfo, 0, "e-stop reset by client %d", client);
  fault_text_[0] = '\0';
  fault_drives_ = 0;
  estop_pid_ = 0;
  estop_slot_ = -1;
  estop_source_ = link::EstopSource::kNone;
  initialised_ = false;  // re-estimate from scratch
  onReset();
  enterState(MachineState::kDisabled);
}

void MachineBase::advanceEnableReply() {
  enable_reply_pending_ = false;
  link::Reply& reply = enable_reply_;
  reply.cycle = cycle_;
  if (state_ == MachineState::kEnabled || state_ == MachineState::kMoving)
    std::snprintf(reply.text, sizeof reply.text, "enabled: every amplifier ready");
  else if (state_ == MachineState::kFault)
    reject(reply, link::RejectReason::kBadState, "enable failed: %s", fault_text_);
  else
    reject(reply, link::RejectReason::kBadState,
           "enable cancelled while waiting for the "
           "amplifiers: the machine is %s",
           link::stateName(state_).data());
  if (generationOf(enable_reply_client_) == enable_reply_generation_)
    queueReply(enable_reply_client_, reply);
}

void MachineBase::advanceAmplifierReset() {
  const std::uint32_t still = amplifiers_faulted_ & all_amplifiers_;
  const bool client_here = generationOf(amplifier_reset_client_) == amplifier_reset_generation_;
  link::Reply& reply = amplifier_reset_reply_;
  reply.cycle = cycle_;
  // A pulse, not a level: the reply waits until the outputs are FALSE again (the faults may
  // clear at the pulse's rising edge, 20 ms before its end).
  if (still == 0 && amplifierResetPulsing() && now_ns_ <= amplifier_reset_deadline_ns_) return;
  if (still == 0) {
    amplifier_reset_pending_ = false;
    if (estop_chain_open_) {  // opened while we waited
      reject(reply, link::RejectReason::kBadState,
             "the e-stop chain is open (estop-ok FALSE): close it first");
    } else {
      completeReset(amplifier_reset_client_);
      std::snprintf(reply.text, sizeof reply.text, "the amplifiers' faults cleared");
    }
  } else if (now_ns_ > amplifier_reset_deadline_ns_) {
    amplifier_reset_pending_ = false;
    reject(reply, link::RejectReason::kBadState,
           "%s %d still reports an amplifier fault %.0f ms after its reset pulse: clear its "
           "cause at the amplifier",
           amplifier_noun_, firstOf(still), 1e-6 * static_cast<double>(kAmplifierResetWaitNs));
  } else {
    return;
  }
  if (client_here) queueReply(amplifier_reset_client_, reply);
}

void MachineBase::reject(link::Reply& reply, link::RejectReason reason, const char* format, ...) {
  reply.status = link::ReplyStatus::kRejected;
  reply.reason = reason;
  va_list args;
  va_start(args, format);
  link::formatTextV(reply.text, sizeof reply.text, format, args);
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
  const bool jogging = state_ == MachineState::kMoving && motion_ == MotionKind::kJog;
  if (jogging && client != owner_) {
    reject(reply, link::RejectReason::kNotOwner, "client %d is jogging", owner_);
    return false;
  }
  if ((c.flags & link::kJogContinue) != 0) {
    if (!jogging || jog_expired_) {
      // Said whole, for whoever reads it: a client tells this case by its reason, not its text.
      reject(reply, link::RejectReason::kJogEnded,
             "jog ended: %s (release and press again to start a new one)",
             jog_expired_ ? "its dead-man expired" : jog_end_);
      return false;
    }
    starts = false;
    return true;
  }
  if (jogging && !jog_expired_) {  // a new press while this client's jog runs: it continues
    starts = false;
    return true;
  }
  if (jogging) {
    reject(reply, link::RejectReason::kBadState,
           "the jog's dead-man expired and it is stopping: press again once it has stopped");
    return false;
  }
  if (state_ == MachineState::kStopping && jog_limit_stop_) {
    // Say what is true: the stop under way is the last jog's, ended at a limit; the limit is
    // why, not the stopping.
    reject(reply, link::RejectReason::kUnreachable, "the last jog %s; still stopping", jog_end_);
    return false;
  }
  if (state_ != MachineState::kEnabled) {
    reject(reply, link::RejectReason::kBadState, "cannot jog while %s",
           link::stateName(state_).data());
    return false;
  }
  starts = true;
  return true;
}

void MachineBase::takeJog(const link::Command& c, std::int64_t now_ns) {
  jog_axis_ = c.axis;
  jog_velocity_ = c.velocity;
  jog_deadline_ns_ = now_ns + static_cast<std::int64_t>(jog_timeout_ * 1e9);
}

double MachineBase::jogVelocityAt(std::int64_t now_ns) {
  if (now_ns > jog_deadline_ns_ && !jog_expired_) {  // dead-man: not refreshed
    jog_expired_ = true;
    jog_velocity_ = 0.0;
    std::snprintf(jog_end_, sizeof jog_end_, "its dead-man expired");
    event(link::EventLevel::kWarning, 0,
          "dead-man: jog of client %d not refreshed within %.0f ms, stopping", owner_,
          1e3 * jog_timeout_);
  }
  return jog_velocity_;
}

std::uint32_t MachineBase::generationOf(int client) const {
  return segment_.clients[client].generation.load(std::memory_order_acquire);
}

void MachineBase::claimMotion(int client, std::uint64_t id, MotionKind kind) {
  if (kind == MotionKind::kJog) jog_expired_ = false;
  // A motion that takes the place of one still running stopped it, for whoever waits on it.
  if (motion_result_ == link::MotionResult::kRunning && motion_slot_ >= 0)
    slot_motions_[motion_slot_].result = link::MotionResult::kStopped;
  owner_ = client;
  owner_generation_ = generationOf(client);
  motion_id_ = id;
  motion_result_ = link::MotionResult::kRunning;
  motion_slot_ = client;
  slot_motions_[client] = link::SlotMotion{id, link::MotionResult::kRunning, 0};
  motion_ = kind;
  enterState(MachineState::kMoving);
}

bool MachineBase::ownerAlive(std::int64_t now_ns) const {
  return owner_ < 0 || clientAlive(owner_, owner_generation_, now_ns);
}

bool MachineBase::clientAlive(int client, std::uint32_t generation, std::int64_t now_ns) const {
  const link::ClientSlot& slot = segment_.clients[client];
  if (slot.generation.load(std::memory_order_acquire) != generation) return false;
  if (slot.pid.load(std::memory_order_acquire) == 0) return false;
  // A heartbeat from the future is a scribbled word, not a sign of life: silence.
  const std::int64_t age = now_ns - slot.heartbeat_ns.load(std::memory_order_acquire);
  return age > -kFutureHeartbeat && age < static_cast<std::int64_t>(watchdog_timeout_ * 1e9);
}

void MachineBase::finishMotion(std::uint32_t result) {
  if (motion_result_ == link::MotionResult::kRunning) {
    motion_result_ = result;
    if (motion_slot_ >= 0) slot_motions_[motion_slot_].result = result;
    motion_end_cycle_ = cycle_;
  }
  if (result == link::MotionResult::kDone) ++motions_completed_;
  owner_ = -1;
}

void MachineBase::startStop(bool disable_after, const char* why) {
  if (state_ == MachineState::kStopping || state_ == MachineState::kEstop) {
    disable_after_stop_ = disable_after_stop_ || disable_after;
    return;
  }
  beginStop(why);
  disable_after_stop_ = disable_after;
  enterState(MachineState::kStopping);
}

void MachineBase::beginStop(const char* why) {
  jog_limit_stop_ = false;
  if (motion_ == MotionKind::kJog && !jog_expired_)
    std::snprintf(jog_end_, sizeof jog_end_, "stopped: %s", why);
  onAbandon(why);
  stop_.start(setpoint_);
  motion_ = MotionKind::kStop;
  if (motion_result_ == link::MotionResult::kRunning && owner_ >= 0)
    finishMotion(link::MotionResult::kStopped);
  owner_ = -1;
  event(link::EventLevel::kInfo, 0, "controlled stop (%s) over %.0f ms", why,
        1e3 * stop_.duration());
}

trajectory::CartesianSetpoint MachineBase::stepStop() {
  const trajectory::CartesianSetpoint& next = stop_.step(advance_);
  if (!stop_.stopped()) return next;
  hold(next.pose);
  if (disable_after_stop_) {
    drives_enabled_ = false;
    motion_ = MotionKind::kNone;
    if (state_ == MachineState::kEstop)
      safetyEvent(link::EventLevel::kWarning, "E-STOP: stopped, drives off; reset to leave it");
    else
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
  std::snprintf(jog_end_, sizeof jog_end_, "stopped at a limit: %s", why);
  jog_limit_stop_ = state_ == MachineState::kStopping;
  return stop_.step(advance_);
}

trajectory::CartesianSetpoint MachineBase::completeMotion(const planar::Pose& at) {
  if (motion_ == MotionKind::kJog && !jog_expired_)
    std::snprintf(jog_end_, sizeof jog_end_, "released");
  finishMotion(link::MotionResult::kDone);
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
  // Keep the first reason.
  if (state_ == MachineState::kFault || (state_ == MachineState::kEstop && fault_text_[0])) return;
  va_list args;
  va_start(args, format);
  link::formatTextV(fault_text_, sizeof fault_text_, format, args);
  va_end(args);
  drives_enabled_ = false;
  enabling_ = false;
  if (owner_ >= 0 || motion_result_ == link::MotionResult::kRunning)
    finishMotion(link::MotionResult::kFaulted);
  // A motion that reached its end in this very cycle did not end well: the supervisor faulted
  // on what it did (a setpoint that jumped, say). Its waiter must hear "faulted", not "done".
  if (motion_result_ == link::MotionResult::kDone && motion_end_cycle_ == cycle_) {
    motion_result_ = link::MotionResult::kFaulted;
    if (motion_slot_ >= 0) slot_motions_[motion_slot_].result = link::MotionResult::kFaulted;
    if (motions_completed_ > 0) --motions_completed_;
  }
  motion_ = MotionKind::kNone;
  event(link::EventLevel::kError, 0, "fault: %s", fault_text_);
  onAbandon(fault_text_);
  // A fault during an e-stop's stop keeps the e-stop latched: reset clears both.
  if (state_ != MachineState::kEstop) enterState(MachineState::kFault);
}

void MachineBase::event(link::EventLevel level, std::uint32_t code, const char* format, ...) {
  va_list args;
  va_start(args, format);
  EventKind* kind = nullptr;
  for (EventKind& k : event_kinds_) {
    if (k.format == format || k.format == nullptr) {
      kind = &k;
      break;
    }
  }
  if (kind == nullptr) {  // more kinds in one second than the table holds: never silent
    publishEvent(level, code, format, args);
  } else {
    kind->format = format;
    if (kind->published < kEventsPerKind) {
      ++kind->published;
      publishEvent(level, code, format, args);
    } else {
      ++kind->suppressed;
      kind->last.cycle = cycle_;
      kind->last.time = time();
      kind->last.level = level;
      kind->last.code = code;
      link::formatTextV(kind->last.text, sizeof kind->last.text, format, args);
    }
  }
  va_end(args);
}

void MachineBase::safetyEvent(link::EventLevel level, const char* format, ...) {
  va_list args;
  va_start(args, format);
  publishEvent(level, 0, format, args);
  va_end(args);
}

void MachineBase::publishEvent(link::EventLevel level, std::uint32_t code, const char* format,
                               va_list args) {
  event_.cycle = cycle_;
  event_.time = time();
  event_.level = level;
  event_.code = code;
  link::formatTextV(event_.text, sizeof event_.text, format, args);
  segment_.events.publishAt(event_count_++, event_);
}

void MachineBase::rollEventWindow() {
  for (EventKind& k : event_kinds_) {
    if (k.format == nullptr) break;
    if (k.suppressed > 0) {
      event_ = k.last;
      link::formatText(event_.text, sizeof event_.text, "%d more like it in the last second: %s",
                       k.suppressed, k.last.text);
      segment_.events.publishAt(event_count_++, event_);
    }
    k = EventKind{};
  }
  event_window_end_ = time() + 1.0;
}

void MachineBase::cycle(std::int64_t now_ns, const CycleTiming& timing) {
  readDrives(now_ns);
  beginCycle(now_ns);
  prepareSetpoint(now_ns);
  setSetpoint(nextSetpoint(now_ns));
  control();
  writeDrives();
  publish(now_ns, timing);
  countCycle();
}

void MachineBase::fillTelemetry(link::TelemetrySample& s, const CycleTiming& timing) const {
  s.cycle = cycle_;
  s.time = time();
  s.state = static_cast<std::uint32_t>(state_);
  s.motion = static_cast<std::uint32_t>(motion_);
  s.wake_latency_us = timing.wake_latency_us;
  s.compute_us = timing.compute_us;
  s.rt_flags = rt_flags_;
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
  for (std::uint32_t i = 0; i < link::kClientSlots; ++i) st.slot_motions[i] = slot_motions_[i];
  std::snprintf(st.fault, sizeof st.fault, "%s", fault_text_);
  st.fault_drives = fault_drives_;
  st.rt_flags = rt_flags_;
  st.rt_priority = rt_priority_;
  st.rt_cpu = rt_cpu_;
  st.lag_ms = first_cycle_ns_ < 0
                  ? 0.0
                  : 1e-6 * static_cast<double>(now_ns - first_cycle_ns_) - 1e3 * time();
  st.estop_pid = state_ == MachineState::kEstop ? estop_pid_ : 0;
  st.estop_slot = state_ == MachineState::kEstop ? static_cast<std::uint32_t>(estop_slot_ + 1) : 0;
  st.estop_ns = state_ == MachineState::kEstop ? estop_ns_ : 0;
  st.estop_source = state_ == MachineState::kEstop ? estop_source_ : link::EstopSource::kNone;
  st.estop_requests_seen = estop_requests_seen_;
  st.commissioning = commissioning_;
  st.homed = homed_ ? 1u : 0u;
  st.homing = homing_method_;
}

}  // namespace nacelle::machine
