// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The RT loop: sleep to the next absolute deadline, run one cycle, count what was late.
// read → update → write happens inside the cycle function; this file owns the clock.

#include <atomic>
#include <cstdint>

#include <time.h>

#include "loop/timing_statistics.hpp"
#include "loop/worst_cycles.hpp"

namespace nacelle::loop {

struct LoopStatistics {
  TimingHistogram wake_latency;  ///< µs from the deadline to the wake-up
  TimingHistogram compute;       ///< µs from the wake-up to the end of the cycle
  WorstCycles slowest;           ///< the cycles of the longest compute
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;  ///< deadlines missed (whole periods skipped)
};

inline std::int64_t toNs(const timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

inline timespec fromNs(std::int64_t ns) {
  return timespec{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}

/// Runs `cycle(now_ns, wake_latency_us, previous_compute_us, statistics)` every `period_ns`
/// until `keep_running(statistics)` returns false. RT thread. When a cycle ends past the next
/// deadline, the loop skips to the next whole period and counts each missed one as an overrun.
template <class Cycle, class KeepRunning>
void runPeriodic(std::int64_t period_ns, LoopStatistics& stats, Cycle&& cycle,
                 KeepRunning&& keep_running) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  std::int64_t deadline = toNs(now) + period_ns;
  double previous_compute_us = 0.0;
  while (keep_running(stats)) {
    const timespec wake = fromNs(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) != 0) {
      // EINTR from a signal: sleep again to the same deadline.
    }
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t woke = toNs(now);
    const double latency_us = static_cast<double>(woke - deadline) * 1e-3;
    stats.wake_latency.record(latency_us);

    cycle(woke, latency_us, previous_compute_us, stats);

    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t done = toNs(now);
    previous_compute_us = static_cast<double>(done - woke) * 1e-3;
    stats.compute.record(previous_compute_us);
    stats.slowest.record(stats.cycles, previous_compute_us);
    ++stats.cycles;
    deadline += period_ns;
    if (done >= deadline) {
      const std::int64_t missed = (done - deadline) / period_ns + 1;
      stats.overruns += static_cast<std::uint64_t>(missed);
      deadline += missed * period_ns;
    }
  }
}

}  // namespace nacelle::loop
