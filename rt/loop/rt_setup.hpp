#pragma once
// Real-time setup of the calling process and thread, in order: lock memory, pin to a CPU,
// no timer slack, SCHED_FIFO. Each refused step is reported, never fatal: the loop still runs, just
// with worse latency (an unprivileged container, a laptop).

#include <string>
#include <vector>

namespace nacelle::loop {

struct RtSetupReport {
  bool memory_locked = false, pinned = false, fifo = false;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

/// `cpu` < 0: no pinning; `priority` 0: no SCHED_FIFO.
RtSetupReport setupRealtime(int cpu, int priority);

}  // namespace nacelle::loop
