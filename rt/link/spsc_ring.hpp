// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Single-producer single-consumer ring in shared memory: wait-free on both sides. Used for a
// client's commands (client → RT) and replies (RT → client), so a client that dies can only
// stall its own rings, never another client's.

#include <atomic>
#include <cstdint>

#include "link/word_copy.hpp"

namespace nacelle::link {

template <class T, std::uint32_t N>
class SpscRing {
  static_assert((N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  /// Producer. False when full.
  bool push(const T& value) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= N) return false;
    atomicStore(slots_[tail % N], value);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer. False when empty.
  bool pop(T& value) {
    bool scribbled = false;
    return pop(value, scribbled);
  }

  /// Consumer. False when empty, or when the indices hold what no producer writes (more than N
  /// records between them: a scribbled segment): then the ring is emptied, `scribbled` set, so
  /// garbage is dropped once instead of read as records for ever.
  bool pop(T& value, bool& scribbled) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    if (head == tail) return false;
    if (tail - head > N) {
      head_.store(tail, std::memory_order_release);
      scribbled = true;
      return false;
    }
    atomicLoad(value, slots_[head % N]);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

 private:
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) T slots_[N];
};

}  // namespace nacelle::link
