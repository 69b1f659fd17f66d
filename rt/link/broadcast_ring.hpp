// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One writer, any number of readers, in shared memory. The writer never waits; each slot is a
// seqlock, so a reader that falls behind sees exactly which records it lost. Used for the
// telemetry (one sample per cycle) and the event log. SeqlockCell is the one-record version,
// for the status block.

#include <atomic>
#include <cstdint>

#include "link/word_copy.hpp"

namespace nacelle::link {

/// What a reader does to a record it copied out (link_layout.hpp's overloads end its texts
/// within their arrays); nothing for other records.
template <class T>
inline void sanitize(T&) {}

template <class T>
class SeqlockCell {
 public:
  /// Writer only (RT thread). `sequence` is the writer's own count (even), kept in its own
  /// memory: a client that scribbles the shared one can spoil at most one read, never make
  /// the cell look busy for ever.
  void write(const T& value, std::uint64_t& sequence) {
    sequence_.store(sequence + 1, std::memory_order_relaxed);
    atomicStore(value_, value);  // release stores: ordered after the odd sequence
    sequence += 2;
    sequence_.store(sequence, std::memory_order_release);
  }
  /// The same with the sequence read back from the cell (tests, single-process writers).
  void write(const T& value) {
    std::uint64_t s = sequence_.load(std::memory_order_relaxed) & ~std::uint64_t{1};
    write(value, s);
  }

  /// Any reader; retries a torn read. False only if the writer kept it busy for `attempts`.
  bool read(T& value, int attempts = 1000) const {
    for (int i = 0; i < attempts; ++i) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if (before & 1) continue;
      atomicLoad(value, value_);  // acquire loads: the re-read below sees any newer sequence
      if (sequence_.load(std::memory_order_relaxed) == before) return true;
    }
    return false;
  }

 private:
  std::atomic<std::uint64_t> sequence_{0};
  T value_{};
};

template <class T, std::uint32_t N>
class BroadcastRing {
  static_assert((N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  static constexpr std::uint32_t kCapacity = N;

  /// Writer only: record number `published()` becomes `value`.
  void publish(const T& value) { publishAt(count_.load(std::memory_order_relaxed), value); }

  /// Writer only: record number `index` becomes `value`; the writer counts its records in its
  /// own memory, so a count scribbled in the segment cannot steer where it writes.
  void publishAt(std::uint64_t index, const T& value) {
    Slot& slot = slots_[index % N];
    slot.sequence.store(2 * index + 1, std::memory_order_relaxed);
    atomicStore(slot.value, value);
    slot.sequence.store(2 * index + 2, std::memory_order_release);
    count_.store(index + 1, std::memory_order_release);
  }

  /// Records published so far; record k exists for k < published(). A hint only: the count
  /// lives in shared memory and any client can scribble it, so readers check it against the
  /// slots (plausibleCount) before they act on it.
  std::uint64_t published() const { return count_.load(std::memory_order_acquire); }

  /// More records than a writer could publish in 10^10 years at 1 MHz: a count past it is a
  /// scribble, and every sequence (2 · index + 2) stays clear of overflow below it.
  static constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 62;

  /// `count` agrees with the slots: record count − 1 is being written or has just been. A
  /// scribbled count does so only by a one-in-2^64 chance (2^63 once passed: 2 · count
  /// overflowed to 0, which an unwritten slot holds).
  bool plausibleCount(std::uint64_t count) const {
    if (count == 0) return true;
    if (count > kMaxCount) return false;
    const std::uint64_t s = slots_[(count - 1) % N].sequence.load(std::memory_order_acquire);
    return s == 2 * count - 1 || s == 2 * count;
  }

  /// The newest record the slots show, found without the count (a reader that starts while
  /// the count is scribbled): one pass over the sequences, slots a scribbler left inconsistent
  /// ignored.
  std::uint64_t newestBySlots() const {
    std::uint64_t newest = 0;
    bool any = false;
    for (std::uint32_t i = 0; i < N; ++i) {
      const std::uint64_t s = slots_[i].sequence.load(std::memory_order_acquire);
      if (s < 2 || (s & 1) != 0 || s > 2 * kMaxCount) continue;
      const std::uint64_t index = s / 2 - 1;
      if (index % N != i) continue;
      if (!any || index > newest) newest = index;
      any = true;
    }
    return any ? newest + 1 : 0;
  }

  enum class ReadResult { kOk, kNotYet, kOverwritten };

  /// Copies record `index` if it is still in the ring.
  ReadResult read(std::uint64_t index, T& value) const {
    const Slot& slot = slots_[index % N];
    const std::uint64_t wanted = 2 * index + 2;
    for (int attempt = 0; attempt < 8; ++attempt) {
      const std::uint64_t before = slot.sequence.load(std::memory_order_acquire);
      if (before < wanted - 1) return ReadResult::kNotYet;
      if (before > wanted) return ReadResult::kOverwritten;
      if (before == wanted - 1) continue;  // being written right now
      atomicLoad(value, slot.value);
      const std::uint64_t after = slot.sequence.load(std::memory_order_relaxed);
      if (after == wanted) return ReadResult::kOk;
      return ReadResult::kOverwritten;
    }
    return ReadResult::kNotYet;
  }

 private:
  struct Slot {
    std::atomic<std::uint64_t> sequence{0};
    T value{};
  };
  alignas(64) std::atomic<std::uint64_t> count_{0};
  Slot slots_[N];
};

/// A reader's cursor on a BroadcastRing: next record to read and how many it has lost.
///
/// It steers by each slot's own sequence and takes the shared count only as a hint it checks:
/// a scribbled count or slot sequence spoils one read at most, never blinds the reader for
/// good, and never shows up as an absurd number of lost records. What could not be true is
/// counted in corruptions() instead.
template <class Ring, class T>
class RingReader {
 public:
  explicit RingReader(const Ring& ring, bool from_now = true) : ring_(&ring), next_(0) {
    if (!from_now) return;
    const std::uint64_t count = ring.published();
    if (ring.plausibleCount(count)) {
      next_ = count;
    } else {
      ++corruptions_;
      next_ = ring.newestBySlots();
    }
  }

  /// Next record, if any. Records overwritten before they were read are counted in missed()
  /// and skipped: the reader resumes at the oldest record still in the ring.
  bool next(T& value) {
    for (std::uint32_t step = 0; step < Ring::kCapacity; ++step) {
      switch (ring_->read(next_, value)) {
        case Ring::ReadResult::kOk:
          ++next_;
          sanitize(value);  // a copy: its texts end within their arrays
          return true;
        case Ring::ReadResult::kNotYet: {
          // Not written yet, unless its sequence was scribbled: then the writer is already
          // past it (by a count that agrees with the slots) and the record is lost.
          const std::uint64_t count = ring_->published();
          if (count <= next_ + 1 || !ring_->plausibleCount(count)) return false;
          // Or the writer wrote it (and more) since we looked: look once more.
          if (ring_->read(next_, value) == Ring::ReadResult::kOk) {
            ++next_;
            sanitize(value);
            return true;
          }
          ++corruptions_;
          ++missed_;
          ++next_;
          break;
        }
        case Ring::ReadResult::kOverwritten:
          if (!skipOverwritten()) return false;
          break;
      }
    }
    return false;
  }

  std::uint64_t missed() const { return missed_; }
  std::uint64_t position() const { return next_; }
  /// Times the ring's count or a slot's sequence held what the writer cannot have written.
  std::uint64_t corruptions() const { return corruptions_; }

 private:
  /// The reader fell behind, or the slot was scribbled. Resume at the oldest record still
  /// in the ring when a count that agrees with the slots shows one, keeping a margin for the
  /// writer about to overwrite the oldest slots; else lose this one record.
  /// False: the slot is scribbled ahead of the writer, whose write of it will repair it.
  bool skipOverwritten() {
    constexpr std::uint64_t kKept = Ring::kCapacity - 16;
    const std::uint64_t count = ring_->published();
    if (!ring_->plausibleCount(count)) {
      ++corruptions_;
      ++missed_;
      ++next_;
      return true;
    }
    if (count <= next_) {
      ++corruptions_;
      return false;
    }
    const std::uint64_t oldest = count > kKept ? count - kKept : 0;
    if (oldest > next_ + 1) {
      missed_ += oldest - next_;
      next_ = oldest;
    } else {
      ++missed_;
      ++next_;
    }
    return true;
  }

  const Ring* ring_;
  std::uint64_t next_;
  std::uint64_t missed_ = 0;
  std::uint64_t corruptions_ = 0;
};

}  // namespace nacelle::link
