// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/link_requests.hpp"

#include <chrono>
#include <cstdio>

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

}  // namespace nacelle::ctl
