// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Real-time setup of the calling process and thread, in order: lock memory, pin to a CPU,
// no timer slack, SCHED_FIFO. Each refused step is reported, never fatal: the loop still runs, just
// with worse latency (an unprivileged container, a laptop).

#include <string>
#include <vector>

namespace nacelle::loop {

struct RtSetupReport {
  bool memory_locked = false, pinned = false, fifo = false;
  int priority = 0, cpu = -1;  ///< obtained
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

/// nacelle-rt's defaults: SCHED_FIFO at this priority, pinned to the last CPU (the first ones
/// take the console and the rest of the desktop).
inline constexpr int kDefaultPriority = 80;
int defaultCpu();

/// `cpu` < 0: no pinning; `priority` 0: no SCHED_FIFO.
RtSetupReport setupRealtime(int cpu, int priority);

}  // namespace nacelle::loop
