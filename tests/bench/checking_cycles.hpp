// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The cycles a machine spends checking a motion, timed one by one: what a check costs the
// real-time loop now that it runs a slice per cycle (nacelle_sim_bench for ARCHI,
// nacelle_dextar_bench for DexTAR).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "link/link_layout.hpp"

namespace nacelle::testing {

/// Times every cycle while `rig` checks the commands `next()` gives, one at a time from rest:
/// the benchmark's time is a cycle's, `p99_us` the 99th percentile of the cycles (the longest
/// one is this shared machine's scheduling, not the check), `cycles_a_check` how many cycles a
/// check's slices took (the motion starts in the last).
template <class Rig, class Next>
void timeCyclesWhileChecking(benchmark::State& state, Rig& rig, Next next) {
  std::uint64_t id = 0;
  std::vector<double> cycle_us;
  long checks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (id == 0) {
      rig.runUntil(link::MachineState::kEnabled, 3000);
      id = rig.send(next());
      ++checks;
    }
    state.ResumeTiming();
    const auto begin = std::chrono::steady_clock::now();
    rig.run(1);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - begin).count();
    state.PauseTiming();
    cycle_us.push_back(us);
    link::Reply r;
    while (rig.segment_->clients[Rig::kClient].replies.pop(r))
      if (r.command_id == id) {
        if (r.status != link::ReplyStatus::kAccepted) state.SkipWithError(r.text);
        id = 0;
      }
    state.ResumeTiming();
  }
  if (cycle_us.empty()) return;
  std::sort(cycle_us.begin(), cycle_us.end());
  state.counters["p99_us"] = cycle_us[cycle_us.size() * 99 / 100];
  state.counters["cycles_a_check"] =
      static_cast<double>(cycle_us.size()) / static_cast<double>(std::max(1L, checks));
}

}  // namespace nacelle::testing
