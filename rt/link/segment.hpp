// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Creating (nacelle-rt) and attaching to (clients) the segment /nacelle-NAME. Not RT code:
// everything here runs before or after the loop and reports problems as LinkError.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "link/link_layout.hpp"

namespace nacelle::link {

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "/nacelle-NAME"; throws LinkError unless NAME is 1–32 of [A-Za-z0-9_-].
std::string segmentPath(const std::string& name);

/// Whether a process with this pid exists (ours or another user's) and is not a zombie.
bool processAlive(std::int32_t pid);
/// Whether a process with this pid exists, zombies included: one cheap system call.
bool processExists(std::int32_t pid);
/// Whether it is stopped (SIGSTOP, a debugger): alive, but it runs no cycle until resumed.
bool processStopped(std::int32_t pid);

/// nacelle-rt's side: creates the segment, mode 0600. An existing segment whose nacelle-rt is
/// gone is replaced; one whose nacelle-rt lives is never taken over.
class SegmentOwner {
 public:
  SegmentOwner(const std::string& name, RobotKind robot, std::int64_t period_ns);
  ~SegmentOwner();
  SegmentOwner(const SegmentOwner&) = delete;
  SegmentOwner& operator=(const SegmentOwner&) = delete;

  Segment& segment() { return *segment_; }
  const std::string& path() const { return path_; }
  /// True when a stale segment of a dead nacelle-rt was replaced at start.
  bool replacedStale() const { return replaced_stale_; }

 private:
  std::string path_;
  Segment* segment_ = nullptr;
  bool replaced_stale_ = false;
};

/// How a client maps the segment: readers (plots, watch, status, recorders) read only and can
/// never disturb nacelle-rt; command clients and the e-stop word need to write.
enum class Access { kReadOnly, kReadWrite };

/// A client's side: maps the segment after checking owner, mode, magic, ABI and layout size.
class SegmentClient {
 public:
  explicit SegmentClient(const std::string& name, std::uint32_t expected_abi = kAbiVersion,
                         Access access = Access::kReadWrite);
  ~SegmentClient();
  SegmentClient(const SegmentClient&) = delete;
  SegmentClient& operator=(const SegmentClient&) = delete;

  /// Writable only with Access::kReadWrite (a read-only mapping faults on a write).
  Segment& segment() { return *segment_; }
  const Segment& segment() const { return *segment_; }
  Access access() const { return access_; }
  /// nacelle-rt's process still exists.
  bool rtAlive() const;

 private:
  std::string path_;
  Segment* segment_ = nullptr;
  Access access_;
};

}  // namespace nacelle::link
