#include "link/link_client.hpp"

#include <time.h>
#include <unistd.h>
#include <thread>

namespace nacelle::link {

std::int64_t monotonicNs() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

LinkClient::LinkClient(const std::string& name, std::uint32_t expected_abi)
    : client_(name, expected_abi) {
  if (!client_.rtAlive())
    throw LinkError("nacelle-rt '" + name + "' is not running (stale segment)");
  Segment& s = client_.segment();
  const std::int32_t me = ::getpid();
  for (std::uint32_t i = 0; i < kClientSlots && slot_ < 0; ++i) {
    std::int32_t owner = s.clients[i].pid.load(std::memory_order_acquire);
    // Free, or left behind by a process that died without releasing it.
    if (owner != 0 && processAlive(owner)) continue;
    if (s.clients[i].pid.compare_exchange_strong(owner, me, std::memory_order_acq_rel)) {
      slot_ = static_cast<int>(i);
      ClientSlot& c = s.clients[i];
      // A new generation: nacelle-rt drops commands a dead predecessor left in the ring.
      c.generation.fetch_add(1, std::memory_order_acq_rel);
      c.heartbeat_ns.store(monotonicNs(), std::memory_order_release);
      Reply stale;
      while (c.replies.pop(stale)) {
      }
    }
  }
  if (slot_ < 0)
    throw LinkError("all " + std::to_string(kClientSlots) + " client slots of '" + name +
                    "' are taken by live processes");
  // Ids carry the slot's generation so a reply to a previous owner is never taken for ours.
  next_id_ = (static_cast<std::uint64_t>(s.clients[slot_].generation.load()) << 32) | 1u;
}

LinkClient::~LinkClient() {
  if (slot_ >= 0) client_.segment().clients[slot_].pid.store(0, std::memory_order_release);
}

std::uint64_t LinkClient::send(Command command) {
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
    while (client_.segment().clients[slot_].replies.pop(reply))
      if (reply.command_id == id) return reply;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    heartbeat();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

Reply LinkClient::request(const Command& command, std::chrono::milliseconds timeout) {
  const std::uint64_t id = send(command);
  const auto reply = waitReply(id, timeout);
  if (!reply)
    throw LinkError("no reply from nacelle-rt within " + std::to_string(timeout.count()) + " ms");
  return *reply;
}

void LinkClient::heartbeat() {
  client_.segment().clients[slot_].heartbeat_ns.store(monotonicNs(), std::memory_order_release);
}

Status LinkClient::status() const {
  Status s;
  if (!client_.segment().status.read(s)) throw LinkError("status block busy: cannot read it");
  return s;
}

bool LinkClient::rtAlive(std::chrono::milliseconds stale) const {
  if (!client_.rtAlive()) return false;
  Status s;
  if (!client_.segment().status.read(s)) return false;
  return monotonicNs() - s.rt_heartbeat_ns < static_cast<std::int64_t>(stale.count()) * 1'000'000;
}

}  // namespace nacelle::link
