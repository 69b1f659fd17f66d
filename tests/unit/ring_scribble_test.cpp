// SPDX-License-Identifier: GPL-3.0-or-later
// A client of the same user can write anything into the segment's rings. A scribbled count or
// slot sequence must spoil one read at most: the reader neither goes blind for good (it did:
// one 8-byte write to the event ring's count stopped nacelle-rt's log for the life of the
// process) nor reports an absurd number of lost records.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>

#include "link/broadcast_ring.hpp"
#include "link/spsc_ring.hpp"

namespace nacelle::link {
namespace {

struct Record {
  std::uint64_t value = 0;
  char text[40] = {};
};

constexpr std::uint32_t kSlots = 256;
using Ring = BroadcastRing<Record, kSlots>;
using Reader = RingReader<Ring, Record>;

/// Where a scribbler would write: the count at the ring's start, the slots right after it,
/// each a sequence word before its record (found from the layout, as a hostile process would).
struct Scribbler {
  explicit Scribbler(Ring& ring) : base(reinterpret_cast<unsigned char*>(&ring)) {}
  void count(std::uint64_t v) const { std::memcpy(base, &v, sizeof v); }
  void sequence(std::uint32_t slot, std::uint64_t v) const {
    std::memcpy(base + kFirstSlot + slot * kSlotSize, &v, sizeof v);
  }
  struct MirrorSlot {
    std::uint64_t sequence;
    Record value;
  };
  static constexpr std::size_t kFirstSlot = sizeof(std::uint64_t);
  static constexpr std::size_t kSlotSize = sizeof(MirrorSlot);
  unsigned char* base;
};

Record record(std::uint64_t v) {
  Record r;
  r.value = v;
  return r;
}

TEST(RingScribble, TheScribblerFindsTheWordsItAimsAt) {
  auto ring = std::make_unique<Ring>();
  ring->publishAt(0, record(1));
  Scribbler(*ring).count(77);
  EXPECT_EQ(ring->published(), 77u);
  Scribbler(*ring).sequence(0, 0);
  Record r;
  EXPECT_EQ(ring->read(0, r), Ring::ReadResult::kNotYet);
}

TEST(RingScribble, AScribbledCountNeitherBlindsNorCountsAsLoss) {
  auto ring = std::make_unique<Ring>();
  std::uint64_t index = 0;
  for (; index < 10; ++index) ring->publishAt(index, record(index));
  Reader reader(*ring, true);
  Scribbler(*ring).count(4611686018427387663ull);
  Record r;
  EXPECT_FALSE(reader.next(r));           // nothing new, whatever the count says
  ring->publishAt(index, record(index));  // the writer's next record (its own index)
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.value, 10u);
  EXPECT_EQ(reader.missed(), 0u);
  // The scribble stays until the writer's next record overwrites it: records still come.
  Scribbler(*ring).count(3);
  ring->publishAt(11, record(11));
  Scribbler(*ring).count(~0ull);
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.value, 11u);
  EXPECT_EQ(reader.missed(), 0u);
}

TEST(RingScribble, ACountOfTwoToTheSixtyThirdIsNoCountAndSkipsNothing) {
  // 2 · 2^63 overflows to 0, the sequence of a slot never written: it once looked plausible,
  // and the reader ran a ring ahead of the writer, never to see its records again.
  auto ring = std::make_unique<Ring>();
  std::uint64_t index = 0;
  for (; index < 10; ++index) ring->publishAt(index, record(index));
  Reader reader(*ring, true);
  for (const std::uint64_t count : {std::uint64_t{1} << 63, (std::uint64_t{1} << 63) + 1,
                                    std::uint64_t{1} << 62 | 1, ~std::uint64_t{0} / 2 + 1}) {
    EXPECT_FALSE(ring->plausibleCount(count)) << count;
    Scribbler(*ring).count(count);
    Record r;
    EXPECT_FALSE(reader.next(r));
    ring->publishAt(index, record(index));
    Scribbler(*ring).count(count);
    ASSERT_TRUE(reader.next(r)) << count;
    EXPECT_EQ(r.value, index);
    ++index;
  }
  EXPECT_EQ(reader.missed(), 0u);
}

TEST(RingScribble, AReaderThatStartsOnAScribbledCountStartsAtTheNewestRecord) {
  auto ring = std::make_unique<Ring>();
  for (std::uint64_t i = 0; i < 300; ++i) ring->publishAt(i, record(i));
  Scribbler(*ring).count(123456789012345ull);
  Reader reader(*ring, true);
  EXPECT_EQ(reader.position(), 300u);
  EXPECT_EQ(reader.corruptions(), 1u);
  ring->publishAt(300, record(300));
  Record r;
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.value, 300u);
}

TEST(RingScribble, AScribbledSlotSequenceLosesThatRecordOnly) {
  auto ring = std::make_unique<Ring>();
  Reader reader(*ring, false);
  for (std::uint64_t i = 0; i < 5; ++i) ring->publishAt(i, record(i));
  Scribbler(*ring).sequence(2, 0);          // "never written"
  Scribbler(*ring).sequence(3, ~0ull - 8);  // "written many laps later"
  Record r;
  std::vector<std::uint64_t> seen;
  while (reader.next(r)) seen.push_back(r.value);
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{0, 1, 4}));
  EXPECT_EQ(reader.missed(), 2u);
  ring->publishAt(5, record(5));
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.value, 5u);
}

TEST(RingScribble, AReaderReallyBehindIsToldTheTrueLoss) {
  auto ring = std::make_unique<Ring>();
  Reader reader(*ring, false);
  const std::uint64_t total = kSlots + 100;
  for (std::uint64_t i = 0; i < total; ++i) ring->publishAt(i, record(i));
  Record r;
  std::uint64_t read = 0;
  while (reader.next(r)) ++read;
  EXPECT_EQ(read + reader.missed(), total);
  EXPECT_EQ(reader.missed(), total - (kSlots - 16));
  EXPECT_EQ(reader.corruptions(), 0u);
}

TEST(RingScribble, UnderRandomScribblingEveryRecordIsReadOrCountedAndNothingIsAbsurd) {
  auto ring = std::make_unique<Ring>();
  Scribbler scribbler(*ring);
  std::mt19937_64 random(20261216);
  Reader reader(*ring, false);
  std::uint64_t index = 0, read = 0;
  Record r;
  for (int round = 0; round < 20000; ++round) {
    const int writes = static_cast<int>(random() % 4);
    for (int w = 0; w < writes; ++w, ++index) ring->publishAt(index, record(index));
    switch (random() % 4) {
      case 0:
        scribbler.count(random());
        break;
      case 1:
        scribbler.sequence(static_cast<std::uint32_t>(random() % kSlots), random());
        break;
      case 2:
        scribbler.sequence(static_cast<std::uint32_t>(random() % kSlots), random() % 64);
        break;
      default:
        break;
    }
    while (reader.next(r)) ++read;
    // A scribble can make it give up a record not yet written, never run far ahead.
    ASSERT_LE(reader.position(), index + 8) << "round " << round;
  }
  // Quiet again: the writer's next records all arrive.
  for (int w = 0; w < 20; ++w, ++index) ring->publishAt(index, record(index));
  std::vector<std::uint64_t> last;
  while (reader.next(r)) last.push_back(r.value);
  ASSERT_FALSE(last.empty()) << "reader at " << reader.position() << ", writer at " << index
                             << ", missed " << reader.missed();
  EXPECT_EQ(last.back(), index - 1);
  EXPECT_LE(reader.missed(), index);  // never an absurd loss
  EXPECT_GT(reader.corruptions(), 0u);
}

// A command ring whose indices were scribbled far apart was read as 2^60 records of garbage, four
// a cycle, for ever: nacelle-rt kept acting on "commands" long after the scribbler stopped.
TEST(RingScribble, AScribbledCommandRingIsEmptiedOnceNotReadForEver) {
  using Commands = SpscRing<Record, 32>;
  auto ring = std::make_unique<Commands>();
  ASSERT_TRUE(ring->push(record(1)));
  // The tail, 64 bytes after the head (each index on its own cache line).
  const std::uint64_t huge = 1ull << 60;
  std::memcpy(reinterpret_cast<unsigned char*>(ring.get()) + 64, &huge, sizeof huge);
  Record r;
  bool scribbled = false;
  EXPECT_FALSE(ring->pop(r, scribbled));
  EXPECT_TRUE(scribbled);
  scribbled = false;
  EXPECT_FALSE(ring->pop(r, scribbled)) << "emptied: nothing more to read";
  EXPECT_FALSE(scribbled);
  // And it works again for its producer.
  ASSERT_TRUE(ring->push(record(7)));
  ASSERT_TRUE(ring->pop(r, scribbled));
  EXPECT_EQ(r.value, 7u);
}

}  // namespace
}  // namespace nacelle::link
