// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Creating (nacelle-rt) and attaching to (clients) the segment /nacelle-NAME. Not RT code:
// everything here runs before or after the loop and reports problems as LinkError.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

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

class NameLock;

/// nacelle-rt's side: takes the name (NameLock), creates the segment, mode 0600, and guards its
/// mapping against the file's truncation (segment_guard.hpp). An existing segment whose
/// nacelle-rt is gone is replaced; one whose nacelle-rt lives is never taken over.
class SegmentOwner {
 public:
  SegmentOwner(const std::string& name, std::string_view robot_name, std::int64_t period_ns);
  /// Removes the segment's file only if it is still this owner's (not one at the same path
  /// made by somebody else after ours was removed).
  ~SegmentOwner();
  SegmentOwner(const SegmentOwner&) = delete;
  SegmentOwner& operator=(const SegmentOwner&) = delete;

  Segment& segment() { return *segment_; }
  const std::string& path() const { return path_; }
  /// True when a stale segment of a dead nacelle-rt was replaced at start.
  bool replacedStale() const { return replaced_stale_; }
  /// The guard's handle: its repair count is what the machine's cycle watches.
  int guard() const { return guard_; }

  /// Non-RT thread, a few times a second: gives a truncated file its size back before a client
  /// faults on it, and answers who holds the name. True if the file had been truncated.
  bool keepWhole();
  /// Our file is no longer at the path (removed, or replaced by another): no client can reach
  /// this machine any more, the e-stop included. Non-RT thread.
  bool fileGone() const;

 private:
  std::string path_;
  std::unique_ptr<NameLock> lock_;
  int fd_ = -1;
  int guard_ = -1;
  Segment* segment_ = nullptr;
  bool replaced_stale_ = false;
};

/// How a client maps the segment: readers (plots, watch, status, recorders) read only and can
/// never disturb nacelle-rt; command clients need to write. kEmergency is for the e-stop and
/// disable words alone: it writes, and attaches to a segment whose header or file looks wrong
/// (scribbled magic, another mode or owner) that the others refuse, because refusing to read a
/// suspicious segment is right and refusing to stop the machine behind it never is.
enum class Access { kReadOnly, kReadWrite, kEmergency };

/// A client's side: maps the segment after checking owner, mode, magic, ABI and layout size
/// (kEmergency: only that it is a regular file as large as a segment), guarded against the
/// file's truncation.
class SegmentClient {
 public:
  explicit SegmentClient(const std::string& name, std::uint32_t expected_abi = kAbiVersion,
                         Access access = Access::kReadWrite);
  ~SegmentClient();
  SegmentClient(const SegmentClient&) = delete;
  SegmentClient& operator=(const SegmentClient&) = delete;

  /// Writable only with Access::kReadWrite or kEmergency (a read-only mapping faults on a write).
  Segment& segment() { return *segment_; }
  const Segment& segment() const { return *segment_; }
  Access access() const { return access_; }
  /// nacelle-rt's process (the one that made the segment we mapped) still exists and the
  /// header still says it is ready.
  bool rtAlive() const;
  /// The pid the header named when we attached: a scribbled rt_pid later cannot make us watch
  /// another process.
  std::int32_t rtPid() const { return rt_pid_; }
  /// What kEmergency found wrong with the segment (empty: nothing).
  const std::string& doubts() const { return doubts_; }

  /// The file was truncated under us and stayed short: zero pages stand in for the segment.
  bool lost() const;
  /// After lost(): maps the segment's file again at the same address (references into it stay
  /// valid), if it is whole and ready again. True if attached again.
  bool reattach();

 private:
  /// Opens the file and checks it; the open descriptor, or throws LinkError.
  int openChecked(std::uint32_t expected_abi);

  std::string path_;
  std::uint32_t expected_abi_;
  int fd_ = -1;
  int guard_ = -1;
  Segment* segment_ = nullptr;
  Access access_;
  std::int32_t rt_pid_ = 0;
  std::string doubts_;
};

}  // namespace nacelle::link
