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
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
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
