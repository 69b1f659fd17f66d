// SPDX-License-Identifier: GPL-3.0-or-later
// A text read from the segment ends within its array, whatever a writer left there: a
// scribbling client could make nacelle-rt's event-log thread and nacelle-ctl read past a
// fixed-size text (AddressSanitizer found both). Every read path copies, then terminates.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "link/broadcast_ring.hpp"
#include "link/link_layout.hpp"
#include "link/link_text.hpp"

namespace nacelle::link {
namespace {

TEST(SegmentText, AStatusWithoutATerminatorIsReadWithItsBound) {
  Status s;
  std::memset(s.fault, 'x', sizeof s.fault);
  std::memset(s.experiment.text, 0xB6, sizeof s.experiment.text);
  sanitize(s);
  EXPECT_EQ(strnlen(s.fault, sizeof s.fault), sizeof s.fault - 1);
  EXPECT_EQ(strnlen(s.experiment.text, sizeof s.experiment.text), sizeof s.experiment.text - 1);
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

TEST(LinkText, WhatFitsIsWrittenWhole) {
  char text[kTextSize];
  formatText(text, sizeof text, "jog ended: stopped at a limit: drive %d at %.4f m", 4, 1.2345);
  EXPECT_STREQ(text, "jog ended: stopped at a limit: drive 4 at 1.2345 m");
  // The RT's longest kinds of message fit the field whole: a refusal naming a pose, a limit
  // and what to do about it (issue 38 found them cut at 120 bytes).
  formatText(text, sizeof text,
             "limit recovery: only slow jogs back inside: (%.4f, %.4f, %.4f) is beyond drive %d's "
             "soft limit (limit %.4f m, reads %.4f m); enable in limit recovery and jog back "
             "inside",
             1.2345, -0.6543, 0.1234, 3, 2.1480, 2.1512);
  EXPECT_EQ(std::string(text).find("…"), std::string::npos) << text;
  EXPECT_NE(std::string(text).find("jog back inside"), std::string::npos) << text;
}

TEST(LinkText, ATextTooLongEndsInAnEllipsisAfterAWholeWord) {
  char text[40];
  formatText(text, sizeof text, "%s",
             "the quick brown fox jumps over the lazy dog again and again");
  const std::string t(text);
  ASSERT_GE(t.size(), 4u);
  EXPECT_EQ(t.substr(t.size() - 3), "…") << t;
  EXPECT_LE(t.size(), sizeof text - 1);
  // Cut at a space: what precedes "…" is a whole word of the original.
  EXPECT_EQ(t, "the quick brown fox jumps over the…") << t;
}

TEST(LinkText, ALongWordIsCutAtACharacterNeverInsideOne) {
  char text[16];
  // θ is two bytes: a cut must not split it.
  formatText(text, sizeof text, "%s", "θθθθθθθθθθθθθθθθθθθθ");
  const std::string t(text);
  EXPECT_EQ(t.substr(t.size() - 3), "…");
  Event e;
  std::snprintf(e.text, sizeof e.text, "%s", text);
  sanitize(e);
  EXPECT_EQ(std::string(e.text).find('?'), std::string::npos) << "valid UTF-8: " << e.text;
}

}  // namespace
}  // namespace nacelle::link
