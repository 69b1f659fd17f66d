// SPDX-License-Identifier: GPL-3.0-or-later
// A text read from the segment ends within its array, whatever a writer left there: a
// scribbling client could make nacelle-rt's event-log thread and nacelle-ctl read past a
// fixed-size text (AddressSanitizer found both). Every read path copies, then terminates.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "link/broadcast_ring.hpp"
#include "link/link_layout.hpp"

namespace nacelle::link {
namespace {

TEST(SegmentText, AStatusWithoutATerminatorIsReadWithItsBound) {
  Status s;
  std::memset(s.fault, 'x', sizeof s.fault);
  std::memset(s.comparison_text, 0xB6, sizeof s.comparison_text);
  sanitize(s);
  EXPECT_EQ(strnlen(s.fault, sizeof s.fault), sizeof s.fault - 1);
  EXPECT_EQ(strnlen(s.comparison_text, sizeof s.comparison_text), sizeof s.comparison_text - 1);
}

TEST(SegmentText, AnEventReadFromTheRingEndsWithinItsText) {
  auto ring = std::make_unique<BroadcastRing<Event, kEventSlots>>();
  Event e;
  std::memset(e.text, 'y', sizeof e.text);  // no terminator, as a scribbler would leave it
  ring->publishAt(0, e);
  RingReader<BroadcastRing<Event, kEventSlots>, Event> reader(*ring, false);
  Event read;
  ASSERT_TRUE(reader.next(read));
  EXPECT_EQ(strnlen(read.text, sizeof read.text), sizeof read.text - 1);
}

TEST(SegmentText, ControlBytesAndBrokenUtf8ReadAsQuestionMarks) {
  Event e;
  // An ANSI escape that would clear a terminal, a bell, a lone continuation byte, a truncated
  // sequence, a C1 CSI; and the RT's own UTF-8 (θ, …) kept as it is.
  std::snprintf(e.text, sizeof e.text, "%s",
                "a\x1b[2Jb\x07"
                "c\x80"
                "d\xe2\x80"
                "e\xc2\x9b"
                "f θ … ok");
  sanitize(e);
  EXPECT_STREQ(e.text, "a?[2Jb?c?d??e??f θ … ok");
}

TEST(SegmentText, AReplyIsTerminatedToo) {
  Reply r;
  std::memset(r.text, 'z', sizeof r.text);
  sanitize(r);
  EXPECT_EQ(r.text[sizeof r.text - 1], '\0');
}

}  // namespace
}  // namespace nacelle::link
