// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/link_client.hpp"

#include "link/status_check.hpp"

#include <time.h>
#include <unistd.h>
#include <limits>
#include <thread>

namespace nacelle::link {
namespace {

/// A silent RT loop for this long is "not responding", not merely late.
constexpr std::chrono::milliseconds kUnresponsive(1000);

/// A slot whose live owner has not heartbeaten for this long, and owns no motion, may be taken
/// by a new client: a stopped (SIGSTOP) or hung process must not lock every operator out. Far
/// above any pause of a live client (the console heartbeats from its own thread every 20 ms,
/// nacelle-ctl while it waits).
constexpr std::int64_t kReclaimAfterNs = 5'000'000'000;

/// ns a status heartbeat may lead our clock (clock reads on two CPUs) and still be a time.
constexpr std::int64_t kFutureHeartbeatNs = 10'000'000;

/// Reads of liveness, a millisecond apart, before a live process with a stale-looking status
/// is called silent: a scribbled word lasts until nacelle-rt's next cycle (0.5–1 ms).
constexpr int kLivenessReads = 5;

std::string notResponding(const std::string& name, std::int32_t pid, const RtLiveness& l) {
  if (l.last_cycle_ms < 0)
    return "nacelle-rt '" + name + "' (pid " + std::to_string(pid) +
           ") is starting: no control cycle yet";
  char ms[32];
  std::snprintf(ms, sizeof ms, "%.0f", l.last_cycle_ms);
  return "nacelle-rt '" + name + "' (pid " + std::to_string(pid) +
         ") is not responding (last cycle " + ms + " ms ago)";
}

}  // namespace

std::int64_t monotonicNs() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

LinkMonitor::LinkMonitor(const std::string& name, Access access, std::uint32_t expected_abi)
    : client_(name, expected_abi, access), name_(name) {
  // An e-stop is written whatever the segment looks like: a dead RT's stale segment costs it
  // nothing, and a live RT behind a scribbled header must still get it.
  if (access != Access::kEmergency && !processAlive(client_.rtPid()))
    throw LinkError("nacelle-rt '" + name + "' is not running (stale segment)");
}

bool LinkMonitor::latestSample(TelemetrySample& out) const {
  const auto& ring = client_.segment().telemetry;
  const std::uint64_t published = ring.published();
  if (published == 0 || !ring.plausibleCount(published)) return false;
  // The newest may be overwritten while it is read only after the ring has gone round.
  return ring.read(published - 1, out) ==
         BroadcastRing<TelemetrySample, kTelemetrySlots>::ReadResult::kOk;
}

double LinkMonitor::latestValue(std::string_view name) const {
  TelemetrySample s;
  const int i = channelIndex(channels(), name);
  return i >= 0 && latestSample(s) ? s.channels[i] : std::numeric_limits<double>::quiet_NaN();
}

Status LinkMonitor::status() const {
  Status s;
  // Busy, or holding what nacelle-rt cannot have written, for longer than a few cycles only if
  // the block is being scribbled: nacelle-rt writes it whole again in its next cycle.
  const char* implausible = nullptr;
  for (int attempt = 0; attempt < 100; ++attempt) {
    if (client_.segment().status.read(s)) {
      sanitize(s);
      implausible = statusImplausibility(s);
      // A heartbeat from the future is a scribbled word, not a clock.
      if (implausible == nullptr && s.rt_heartbeat_ns > monotonicNs() + kFutureHeartbeatNs)
        implausible = "its last cycle is in the future";
      if (implausible == nullptr) return s;
      ++corruptions_;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (implausible != nullptr)
    throw LinkError(std::string("the status block holds what nacelle-rt cannot have written (") +
                    implausible + ") for 20 ms: another process is writing into the segment");
  throw LinkError("status block busy for 20 ms: cannot read it");
}

RtLiveness LinkMonitor::livenessOnce(std::chrono::milliseconds stale) const {
  RtLiveness l;
  const std::int32_t pid = client_.rtPid();
  // The pid we attached to, not the header's (a scribble away from any other process's), and
  // no magic: a scribbled magic is no sign of death, and an RT that ended has no process.
  // The cheap test first (polled at 50 Hz by the console); /proc only when the loop is silent,
  // which is when a zombie would show.
  l.process = processExists(pid);
  Status s;
  try {
    s = status();  // retried: a read torn by a preempted writer is not a dead RT
  } catch (const LinkError&) {
    return l;
  }
  if (s.rt_heartbeat_ns == 0) {
    l.last_cycle_ms = -1.0;  // no cycle yet
    return l;
  }
  l.last_cycle_ms = 1e-6 * static_cast<double>(monotonicNs() - s.rt_heartbeat_ns);
  l.fresh =
      l.process && l.last_cycle_ms >= -1.0 && l.last_cycle_ms < static_cast<double>(stale.count());
  if (!l.fresh && l.process) l.process = processAlive(pid);
  return l;
}

RtLiveness LinkMonitor::liveness(std::chrono::milliseconds stale) const {
  // The file truncated under us and left short: attach again once nacelle-rt has mended it.
  if (client_.lost()) const_cast<SegmentClient&>(client_).reattach();
  // Several reads: one scribbled word (the magic, a heartbeat) must not make a live RT look
  // dead, and nacelle-rt restores the header every cycle, so within a few periods a read of a
  // live RT comes out right. A dead one is dead in every read.
  RtLiveness l = livenessOnce(stale);
  for (int attempt = 1; attempt < kLivenessReads && !l.fresh; ++attempt) {
    if (!l.process) break;  // its process is gone: no doubt
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    l = livenessOnce(stale);
  }
  return l;
}

bool LinkMonitor::rtAlive(std::chrono::milliseconds stale) const {
  return liveness(stale).fresh;
}

std::uint64_t LinkMonitor::requestDisable() {
  if (client_.access() == Access::kReadOnly)
    throw LinkError("a disable needs the segment open for writing");
  SegmentHeader& h = client_.segment().header;
  h.disable_pid.store(::getpid(), std::memory_order_release);
  return h.disable_requests.fetch_add(1, std::memory_order_acq_rel) + 1;
}

std::uint64_t LinkMonitor::requestEstop() {
  if (client_.access() == Access::kReadOnly)
    throw LinkError("an e-stop needs the segment open for writing");
  SegmentHeader& h = client_.segment().header;
  h.estop_pid.store(::getpid(), std::memory_order_release);
  return h.estop_requests.fetch_add(1, std::memory_order_acq_rel) + 1;
}

LinkClient::LinkClient(const std::string& name, std::uint32_t expected_abi)
    : LinkMonitor(name, Access::kReadWrite, expected_abi) {
  const RtLiveness alive = liveness(kUnresponsive);
  if (!alive.fresh) throw LinkError(notResponding(name, header().rt_pid, alive));
  Segment& s = client_.segment();
  const std::int32_t me = ::getpid();
  // Two passes: a free slot (or one left behind by a process that died without releasing it)
  // first; only if there is none, one whose owner lives but has long been silent.
  for (int pass = 0; pass < 2 && slot_ < 0; ++pass)
    for (std::uint32_t i = 0; i < kClientSlots && slot_ < 0; ++i) {
      std::int32_t owner = s.clients[i].pid.load(std::memory_order_acquire);
      if (owner != 0 && processAlive(owner)) {
        if (pass == 0) continue;
        const std::int64_t silent =
            monotonicNs() - s.clients[i].heartbeat_ns.load(std::memory_order_acquire);
        if (silent < kReclaimAfterNs) continue;
        if (status().motion_owner == static_cast<std::int32_t>(i)) continue;  // its watchdog rules
        reclaimed_from_ = owner;
      }
      if (s.clients[i].pid.compare_exchange_strong(owner, me, std::memory_order_acq_rel)) {
        slot_ = static_cast<int>(i);
        ClientSlot& c = s.clients[i];
        // A new generation: nacelle-rt drops commands a dead predecessor left in the ring.
        c.generation.fetch_add(1, std::memory_order_acq_rel);
        c.heartbeat_ns.store(monotonicNs(), std::memory_order_release);
        // Bounded: the ring's indices are in shared memory, and garbage there must not hang us.
        Reply stale;
        for (std::uint32_t n = 0; n < kReplySlots && c.replies.pop(stale); ++n) {
        }
      }
    }
  if (slot_ < 0)
    throw LinkError("all " + std::to_string(kClientSlots) + " command slots of '" + name +
                    "' are taken by live processes (readers take none; the e-stop needs none)");
  // Ids carry the slot's generation so a reply to a previous owner is never taken for ours.
  generation_ = s.clients[slot_].generation.load();
  next_id_ = (static_cast<std::uint64_t>(generation_) << 32) | 1u;
}

LinkClient::~LinkClient() {
  // Only if still ours: a slot taken over while we were stopped belongs to its new owner.
  std::int32_t me = ::getpid();
  if (slot_ >= 0 && ownsSlot())
    client_.segment().clients[slot_].pid.compare_exchange_strong(me, 0, std::memory_order_acq_rel);
}

bool LinkClient::ownsSlot() const {
  const ClientSlot& c = client_.segment().clients[slot_];
  return c.pid.load(std::memory_order_acquire) == ::getpid() &&
         c.generation.load(std::memory_order_acquire) == generation_;
}

void LinkClient::requireSlot() const {
  if (!ownsSlot())
    throw LinkError("this client's command slot " + std::to_string(slot_) +
                    " was given to another client: this process was silent for over " +
                    std::to_string(kReclaimAfterNs / 1'000'000'000) +
                    " s (stopped or hung) while it held no motion");
}

std::optional<std::uint32_t> LinkClient::motionResult(const Status& s, std::uint64_t id) const {
  const SlotMotion& m = s.slot_motions[slot_];
  if (m.id != id) return std::nullopt;
  return m.result;
}

std::uint64_t LinkClient::send(Command command) {
  requireSlot();
  command.id = next_id_++;
  heartbeat();
  if (!client_.segment().clients[slot_].commands.push(command))
    throw LinkError("command ring full: nacelle-rt is not taking commands");
  return command.id;
}

std::optional<Reply> LinkClient::waitReply(std::uint64_t id, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  Reply reply;
  while (true) {
    bool scribbled = false;  // a scribbled ring is emptied: the reply, if lost, times out
    for (std::uint32_t n = 0;
         n < kReplySlots && client_.segment().clients[slot_].replies.pop(reply, scribbled); ++n)
      if (reply.command_id == id) {
        sanitize(reply);
        return reply;
      }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    requireSlot();
    heartbeat();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

std::optional<Reply> LinkClient::takeReply() {
  requireSlot();
  Reply reply;
  bool scribbled = false;  // a scribbled ring is emptied: its replies time out at the caller
  if (!client_.segment().clients[slot_].replies.pop(reply, scribbled)) return std::nullopt;
  sanitize(reply);
  return reply;
}

Reply LinkClient::request(const Command& command, std::chrono::milliseconds timeout) {
  const std::uint64_t id = send(command);
  const auto reply = waitReply(id, timeout);
  if (!reply) {
    const RtLiveness alive = liveness(kUnresponsive);
    if (!alive.fresh) throw LinkError(notResponding(name_, header().rt_pid, alive));
    throw LinkError("no reply from nacelle-rt within " + std::to_string(timeout.count()) + " ms");
  }
  return *reply;
}

bool LinkClient::heartbeat() {
  if (!ownsSlot()) return false;  // never beat for the slot's new owner
  client_.segment().clients[slot_].heartbeat_ns.store(monotonicNs(), std::memory_order_release);
  return true;
}

}  // namespace nacelle::link
