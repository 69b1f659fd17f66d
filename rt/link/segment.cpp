// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/segment.hpp"

#include "link/name_lock.hpp"
#include "link/segment_guard.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

namespace nacelle::link {
namespace {

std::string systemError(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

Segment* mapSegment(int fd, const std::string& path, Access access = Access::kReadWrite) {
  const int protection = access == Access::kReadOnly ? PROT_READ : PROT_READ | PROT_WRITE;
  void* memory = ::mmap(nullptr, sizeof(Segment), protection, MAP_SHARED, fd, 0);
  if (memory == MAP_FAILED) throw LinkError(systemError("cannot map " + path));
  return static_cast<Segment*>(memory);
}

}  // namespace

std::string segmentPath(const std::string& name) {
  if (name.empty() || name.size() > 32)
    throw LinkError("instance name must be 1 to 32 characters, got '" + name + "'");
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      throw LinkError("instance name may hold letters, digits, '-' and '_' only, got '" + name +
                      "'");
  return "/nacelle-" + name;
}

namespace {

/// The state letter of /proc/PID/stat ('R', 'S', 'T', 'Z', ...), 0 if unknown.
char procState(std::int32_t pid) {
  char path[64];
  std::snprintf(path, sizeof path, "/proc/%d/stat", pid);
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) return 0;
  char line[512] = {};
  const std::size_t n = std::fread(line, 1, sizeof line - 1, f);
  std::fclose(f);
  line[n] = '\0';
  // "pid (comm) S ...": comm may hold spaces and parentheses; the state follows the last ')'.
  const char* close = std::strrchr(line, ')');
  return close != nullptr && close[1] == ' ' ? close[2] : 0;
}

}  // namespace

bool processExists(std::int32_t pid) {
  return pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM);
}

bool processAlive(std::int32_t pid) {
  if (!processExists(pid)) return false;
  return procState(pid) != 'Z';  // a zombie has died, only its parent has not reaped it
}

bool processStopped(std::int32_t pid) {
  const char state = pid > 0 ? procState(pid) : 0;
  return state == 'T' || state == 't';
}

namespace {

int protectionOf(Access access) {
  return access == Access::kReadOnly ? PROT_READ : PROT_READ | PROT_WRITE;
}

/// Whether `fd` is the file at `path` in /dev/shm (same device and inode).
bool sameFile(int fd, const std::string& path) {
  struct stat ours {
  }, there{};
  if (::fstat(fd, &ours) != 0) return false;
  const int probe = ::shm_open(path.c_str(), O_RDONLY | O_NONBLOCK, 0);
  if (probe < 0) return false;
  const bool same =
      ::fstat(probe, &there) == 0 && there.st_dev == ours.st_dev && there.st_ino == ours.st_ino;
  ::close(probe);
  return same;
}

}  // namespace

SegmentOwner::SegmentOwner(const std::string& name, std::string_view robot_name,
                           std::int64_t period_ns)
    : path_(segmentPath(name)), lock_(std::make_unique<NameLock>(name)) {
  // The name is ours from here on: no other nacelle-rt (of this build or later) runs under it,
  // so whatever sits at the path was left by one that has gone.
  int fd = ::shm_open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno == EEXIST) {
    // Something sits at our path. Ours to replace only if it is a Nacelle segment of our own
    // user whose nacelle-rt is gone; anything else is left exactly as it is.
    // Non-blocking: a FIFO someone put at our path must not hang us in open().
    const int existing = ::shm_open(path_.c_str(), O_RDONLY | O_NONBLOCK, 0);
    if (existing < 0)
      throw LinkError(systemError("/dev/shm" + path_ + " exists and cannot be inspected") +
                      "; not touching it: choose another --name");
    struct stat info {};
    std::uint64_t magic = 0;
    std::int32_t owner_pid = 0;
    const bool stat_ok = ::fstat(existing, &info) == 0;
    if (stat_ok && static_cast<std::size_t>(info.st_size) >= sizeof(SegmentHeader)) {
      void* memory = ::mmap(nullptr, sizeof(SegmentHeader), PROT_READ, MAP_SHARED, existing, 0);
      if (memory != MAP_FAILED) {
        const auto* h = static_cast<const SegmentHeader*>(memory);
        magic = h->magic.load(std::memory_order_acquire);
        owner_pid = h->rt_pid;
        ::munmap(memory, sizeof(SegmentHeader));
      }
    }
    ::close(existing);
    if (!stat_ok) throw LinkError(systemError("cannot inspect /dev/shm" + path_));
    if (!S_ISREG(info.st_mode))
      throw LinkError("/dev/shm" + path_ +
                      " is not a shared-memory segment (not a regular file): not touching it; "
                      "remove it by hand if it is yours, or choose another --name");
    if (info.st_uid != ::geteuid())
      throw LinkError("/dev/shm" + path_ + " belongs to uid " + std::to_string(info.st_uid) +
                      ", not to us (uid " + std::to_string(::geteuid()) +
                      "): not touching it; choose another --name, or have its owner remove it");
    // Empty: a segment truncated to nothing after (or while killing) its nacelle-rt. It holds
    // nothing anyone could lose, and under our lock nobody else uses the name. A file with
    // bytes but no magic may be somebody's data: refused below.
    const bool truncated = info.st_size == 0;
    if (!truncated && magic != kMagic)
      throw LinkError("/dev/shm" + path_ +
                      " is not a Nacelle segment (no magic): not touching it; remove it by hand "
                      "if it is yours, or choose another --name");
    // An RT of an earlier build holds no lock: its pid still decides.
    if (!truncated && owner_pid != ::getpid() && processAlive(owner_pid)) {
      if (processStopped(owner_pid))
        throw LinkError("nacelle-rt pid " + std::to_string(owner_pid) + " holds '" + name +
                        "' but is stopped (SIGSTOP?) and may resume: end it (kill -CONT, then "
                        "kill) or choose another --name");
      throw LinkError("another nacelle-rt (pid " + std::to_string(owner_pid) + ") runs as '" +
                      name + "'; choose another --name");
    }
    ::shm_unlink(path_.c_str());
    replaced_stale_ = true;
    fd = ::shm_open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  }
  if (fd < 0) throw LinkError(systemError("cannot create " + path_));
  if (::ftruncate(fd, sizeof(Segment)) != 0) {
    ::close(fd);
    ::shm_unlink(path_.c_str());
    throw LinkError(systemError("cannot size " + path_));
  }
  try {
    segment_ = mapSegment(fd, path_);
  } catch (...) {
    ::close(fd);
    ::shm_unlink(path_.c_str());
    throw;
  }
  // Kept open: the guard gives the file its size back through it.
  fd_ = fd;
  guard_ = guardMapping(segment_, sizeof(Segment), fd_, PROT_READ | PROT_WRITE, GuardRole::kOwner);
  new (segment_) Segment();
  SegmentHeader& h = segment_->header;
  h.abi_version = kAbiVersion;
  h.layout_size = sizeof(Segment);
  robot_name.copy(h.robot_name, sizeof h.robot_name - 1);
  h.period_ns = period_ns;
  h.rt_pid = ::getpid();
  h.telemetry_slots = kTelemetrySlots;
  h.magic.store(kMagic, std::memory_order_release);
}

SegmentOwner::~SegmentOwner() {
  const bool ours = fd_ >= 0 && sameFile(fd_, path_);
  if (segment_ != nullptr) {
    segment_->header.magic.store(0, std::memory_order_release);
    unguardMapping(guard_);
    ::munmap(segment_, sizeof(Segment));
  }
  if (ours) ::shm_unlink(path_.c_str());
  if (fd_ >= 0) ::close(fd_);
}

bool SegmentOwner::keepWhole() {
  lock_->dismissCallers();
  return guardKeepWhole(guard_);
}

bool SegmentOwner::fileGone() const {
  return !sameFile(fd_, path_);
}

SegmentClient::SegmentClient(const std::string& name, std::uint32_t expected_abi, Access access)
    : path_(segmentPath(name)), expected_abi_(expected_abi), access_(access) {
  fd_ = openChecked(expected_abi);
  try {
    segment_ = mapSegment(fd_, path_,
                          access == Access::kReadOnly ? Access::kReadOnly : Access::kReadWrite);
  } catch (...) {
    ::close(fd_);
    throw;
  }
  guard_ = guardMapping(segment_, sizeof(Segment), fd_, protectionOf(access), GuardRole::kClient);
}

int SegmentClient::openChecked(std::uint32_t expected_abi) {
  const std::string name = path_.substr(std::strlen("/nacelle-"));
  const bool emergency = access_ == Access::kEmergency;
  // Non-blocking: a FIFO at the path must not hang a client in open().
  const int fd =
      ::shm_open(path_.c_str(), (access_ == Access::kReadOnly ? O_RDONLY : O_RDWR) | O_NONBLOCK, 0);
  if (fd < 0) {
    if (errno == ENOENT) {
      const std::int32_t holder = NameLock::holder(name);
      if (holder > 0)
        throw LinkError("nacelle-rt '" + name + "' (pid " + std::to_string(holder) +
                        ") runs, but its segment " + path_ +
                        " was removed by another process: no client can reach it; it stops "
                        "the robot and exits on its own once it notices (within a second)");
      throw LinkError("no nacelle-rt runs as '" + name + "' (no " + path_ + ")");
    }
    throw LinkError(systemError("cannot open " + path_));
  }
  const auto refuse = [fd](const std::string& problem) {
    ::close(fd);
    throw LinkError(problem);
  };
  struct stat info {};
  if (::fstat(fd, &info) != 0) refuse(systemError("cannot inspect " + path_));
  if (!S_ISREG(info.st_mode))
    refuse(path_ + " is not a shared-memory segment (not a regular file): refusing to attach");
  if (info.st_uid != ::geteuid()) {
    const std::string problem = path_ + " belongs to uid " + std::to_string(info.st_uid) +
                                ", not to us (uid " + std::to_string(::geteuid()) + ")";
    if (!emergency) refuse(problem + ": refusing to attach");
    doubts_ += (doubts_.empty() ? "" : "; ") + problem;
  }
  if ((info.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(info.st_mode & 07777));
    const std::string problem = path_ + " is readable or writable by others (mode " + mode + ")";
    if (!emergency) refuse(problem + ": refusing to attach");
    doubts_ += (doubts_.empty() ? "" : "; ") + problem;
  }
  const auto file_size = static_cast<std::size_t>(info.st_size);
  if (file_size < sizeof(Segment) && (emergency || file_size < sizeof(SegmentHeader)))
    refuse(path_ + " is " + std::to_string(file_size) + " bytes, smaller than a Nacelle segment (" +
           std::to_string(sizeof(Segment)) + "): truncated by another process, or not one");
  // Read the header alone first: a segment of another ABI may have another size.
  void* head = ::mmap(nullptr, sizeof(SegmentHeader), PROT_READ, MAP_SHARED, fd, 0);
  if (head == MAP_FAILED) refuse(systemError("cannot map " + path_));
  const auto* h = static_cast<const SegmentHeader*>(head);
  // The header is read several times: nacelle-rt restores a scribbled header every cycle, so
  // one read that looks wrong may be a scribbler's, and a few periods later it is right again.
  std::string problem;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const std::uint64_t magic = h->magic.load(std::memory_order_acquire);
    const std::uint32_t abi = h->abi_version, size = h->layout_size;
    rt_pid_ = h->rt_pid;
    if (magic != kMagic)
      problem = path_ + " is not a ready Nacelle segment (bad magic; nacelle-rt starting or gone?)";
    else if (abi != expected_abi)
      problem = path_ + " speaks link ABI " + std::to_string(abi) + ", this program speaks " +
                std::to_string(expected_abi) +
                ": use matching builds of nacelle-rt and its clients";
    else if (size != sizeof(Segment))
      problem = path_ + " says its layout is " + std::to_string(size) +
                " bytes, this program's is " + std::to_string(sizeof(Segment));
    else if (file_size < sizeof(Segment))
      problem = path_ + " is " + std::to_string(file_size) + " bytes, this program's layout is " +
                std::to_string(sizeof(Segment)) + ": truncated by another process?";
    else
      problem.clear();
    // No magic at all is a segment being made or an RT that has ended, not a scribble.
    if (problem.empty() || (magic == 0 && !emergency)) break;
    const timespec ms{0, 1'000'000};
    ::nanosleep(&ms, nullptr);
  }
  ::munmap(head, sizeof(SegmentHeader));
  if (!problem.empty()) {
    if (!emergency) refuse(problem);
    doubts_ += (doubts_.empty() ? "" : "; ") + problem;
  }
  return fd;
}

SegmentClient::~SegmentClient() {
  if (segment_ != nullptr) {
    unguardMapping(guard_);
    ::munmap(segment_, sizeof(Segment));
  }
  if (fd_ >= 0) ::close(fd_);
}

bool SegmentClient::lost() const {
  return guardLost(guard_);
}

bool SegmentClient::reattach() {
  int fd = -1;
  try {
    doubts_.clear();
    fd = openChecked(expected_abi_);
  } catch (const LinkError&) {
    return false;
  }
  void* memory =
      ::mmap(segment_, sizeof(Segment), protectionOf(access_), MAP_SHARED | MAP_FIXED, fd, 0);
  if (memory == MAP_FAILED) {
    ::close(fd);
    return false;
  }
  unguardMapping(guard_);
  ::close(fd_);
  fd_ = fd;
  guard_ = guardMapping(segment_, sizeof(Segment), fd_, protectionOf(access_), GuardRole::kClient);
  return true;
}

bool SegmentClient::rtAlive() const {
  return segment_->header.magic.load(std::memory_order_acquire) == kMagic && processAlive(rt_pid_);
}

}  // namespace nacelle::link
