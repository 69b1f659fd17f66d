// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/link_requests.hpp"

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "link/link_names.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::ctl {

void reportRejection(const link::Reply& reply) {
  std::fprintf(stderr, "nacelle-ctl: rejected (%s): %s\n", link::reasonName(reply.reason).data(),
               reply.text);
}

bool send(link::LinkClient& client, const link::Command& command, bool quiet) {
  const link::Reply r = client.request(command, std::chrono::milliseconds(2000));
  if (r.status == link::ReplyStatus::kAccepted) return true;
  if (!quiet) reportRejection(r);
  return false;
}

void requireResponsive(const link::LinkMonitor& rt, const std::string& name) {
  const link::RtLiveness l = rt.liveness(std::chrono::milliseconds(1000));
  if (l.fresh) return;
  char text[160];
  if (l.last_cycle_ms < 0)
    std::snprintf(text, sizeof text, "nacelle-rt '%s' is starting: no control cycle yet",
                  name.c_str());
  else
    std::snprintf(text, sizeof text,
                  "nacelle-rt '%s' (pid %d) is not responding (last cycle %.0f ms ago)",
                  name.c_str(), rt.rtPid(), l.last_cycle_ms);
  throw link::LinkError(text);
}

bool keepAlive(link::LinkClient& client, std::chrono::milliseconds duration) {
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    if (!client.heartbeat() || !client.rtAlive()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool moveAndWait(link::LinkClient& client, const double* pose, double duration, std::string& why) {
  link::Command c{};
  c.type = link::CommandType::kMoveTo;
  for (int i = 0; i < 3; ++i) c.pose[i] = pose[i];
  c.duration = duration;
  c.profile = static_cast<std::int32_t>(trajectory::ProfileKind::kQuintic);
  const std::uint64_t id = client.send(c);
  const std::optional<link::Reply> r = client.waitReply(id, std::chrono::seconds(10));
  if (!r) {
    why = "no reply from nacelle-rt within 10 s";
    return false;
  }
  if (r->status != link::ReplyStatus::kAccepted) {
    why = std::string("refused: ") + r->text;
    return false;
  }
  while (true) {
    if (!client.heartbeat() || !client.rtAlive()) {
      why = "lost nacelle-rt (or this client's slot) during the move";
      return false;
    }
    const link::Status s = client.status();
    const std::optional<std::uint32_t> ended = client.motionResult(s, id);
    if (ended && *ended == link::MotionResult::kDone) return true;
    if (ended && *ended != link::MotionResult::kRunning) {
      why = std::string("the move ended ") + std::string(link::motionResultName(*ended)) + ": " +
            s.fault;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace nacelle::ctl
