// SPDX-License-Identifier: GPL-3.0-or-later
// The link's rings under concurrent load, built with ThreadSanitizer: one writer and several
// readers hammer each ring; every record read must be whole and in order, every loss counted,
// and TSan must report nothing (it exits non-zero on a report).
//
// No GoogleTest here: it is not built with TSan, and mixing would hide or fake reports.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <thread>
#include <vector>

#include "link/broadcast_ring.hpp"
#include "link/spsc_ring.hpp"

namespace {

using namespace nacelle::link;

struct Record {
  std::uint64_t words[16];
};

Record make(std::uint64_t index) {
  Record r;
  for (auto& w : r.words) w = index;
  return r;
}

bool whole(const Record& r) {
  for (const auto w : r.words)
    if (w != r.words[0]) return false;
  return true;
}

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "FAILED: %s\n", what);
    ++failures;
  }
}

void broadcastRing() {
  constexpr std::uint64_t kRecords = 300000;
  auto ring = std::make_unique<BroadcastRing<Record, 256>>();
  std::atomic<bool> done{false};
  std::vector<std::thread> readers;
  std::atomic<int> bad{0};
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&, r] {
      RingReader<BroadcastRing<Record, 256>, Record> reader(*ring, false);
      Record rec;
      std::uint64_t received = 0, last = 0;
      bool first = true;
      while (true) {
        const bool finishing = done.load(std::memory_order_acquire);
        while (reader.next(rec)) {
          if (!whole(rec) || (!first && rec.words[0] <= last)) bad.fetch_add(1);
          last = rec.words[0];
          first = false;
          ++received;
        }
        if (finishing) break;
        if (r == 2) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a slow reader
      }
      // Every record was either read or counted as missed.
      if (received + reader.missed() != kRecords) bad.fetch_add(1);
    });
  }
  for (std::uint64_t i = 0; i < kRecords; ++i) ring->publish(make(i));
  done.store(true, std::memory_order_release);
  for (auto& t : readers) t.join();
  check(bad.load() == 0, "broadcast ring: torn, out of order or unaccounted records");
}

void spscRing() {
  constexpr std::uint64_t kRecords = 300000;
  auto ring = std::make_unique<SpscRing<Record, 32>>();
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kRecords;)
      if (ring->push(make(i))) ++i;
  });
  std::uint64_t expected = 0;
  bool ok = true;
  Record rec;
  while (expected < kRecords) {
    if (ring->pop(rec)) {
      ok = ok && whole(rec) && rec.words[0] == expected;
      ++expected;
    }
  }
  producer.join();
  check(ok, "spsc ring: lost, torn or reordered records");
}

void seqlockCell() {
  auto cell = std::make_unique<SeqlockCell<Record>>();
  std::atomic<bool> done{false};
  std::atomic<int> bad{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r) {
    readers.emplace_back([&] {
      Record rec;
      std::uint64_t last = 0;
      while (!done.load(std::memory_order_acquire)) {
        if (cell->read(rec)) {
          if (!whole(rec) || rec.words[0] < last) bad.fetch_add(1);
          last = rec.words[0];
        }
      }
    });
  }
  for (std::uint64_t i = 1; i <= 300000; ++i) cell->write(make(i));
  done.store(true, std::memory_order_release);
  for (auto& t : readers) t.join();
  check(bad.load() == 0, "seqlock cell: torn or stale reads");
}

}  // namespace

int main() {
  broadcastRing();
  spscRing();
  seqlockCell();
  if (failures == 0) std::printf("rings: all records whole, ordered and accounted for\n");
  return failures == 0 ? 0 : 1;
}
