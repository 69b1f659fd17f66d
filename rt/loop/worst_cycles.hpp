// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The slowest cycles of a run and when they ran: a maximum alone cannot tell the first cycle's
// cold caches or a move's start from a cycle the host interrupted at random (the benchmark
// archi/rt-cycle-through-the-papers-comparison tells the cycles' own cost apart). Fixed size,
// allocation-free, O(kKept) per cycle: RT thread.

#include <array>
#include <cstddef>
#include <cstdint>

namespace nacelle::loop {

struct SlowCycle {
  std::uint64_t cycle = 0;  ///< its number, 0 the first
  double compute_us = 0.0;  ///< from its wake-up to its end
};

class WorstCycles {
 public:
  static constexpr std::size_t kKept = 8;

  void record(std::uint64_t cycle, double compute_us) {
    if (count_ == kKept && compute_us <= kept_[count_ - 1].compute_us) return;
    // Insertion into the descending list, dropping the last when full.
    std::size_t i = count_ < kKept ? count_++ : kKept - 1;
    for (; i > 0 && kept_[i - 1].compute_us < compute_us; --i) kept_[i] = kept_[i - 1];
    kept_[i] = SlowCycle{cycle, compute_us};
  }

  /// The slowest first.
  const SlowCycle* begin() const { return kept_.data(); }
  const SlowCycle* end() const { return kept_.data() + count_; }
  std::size_t size() const { return count_; }

 private:
  std::array<SlowCycle, kKept> kept_{};
  std::size_t count_ = 0;
};

}  // namespace nacelle::loop
