#include "link/segment.hpp"

#include <cerrno>
#include <cstring>
#include <new>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace nacelle::link {
namespace {

std::string systemError(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

Segment* mapSegment(int fd, const std::string& path) {
  void* memory = ::mmap(nullptr, sizeof(Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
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

bool processAlive(std::int32_t pid) {
  if (pid <= 0) return false;
  return ::kill(pid, 0) == 0 || errno == EPERM;
}

SegmentOwner::SegmentOwner(const std::string& name, RobotKind robot, std::int64_t period_ns)
    : path_(segmentPath(name)) {
  int fd = ::shm_open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno == EEXIST) {
    // Someone's segment: ours to replace only if its nacelle-rt is gone.
    const int existing = ::shm_open(path_.c_str(), O_RDONLY, 0);
    std::int32_t owner_pid = 0;
    struct stat info {};
    if (existing >= 0 && ::fstat(existing, &info) == 0 &&
        static_cast<std::size_t>(info.st_size) >= sizeof(SegmentHeader)) {
      void* memory = ::mmap(nullptr, sizeof(SegmentHeader), PROT_READ, MAP_SHARED, existing, 0);
      if (memory != MAP_FAILED) {
        owner_pid = static_cast<const SegmentHeader*>(memory)->rt_pid;
        ::munmap(memory, sizeof(SegmentHeader));
      }
    }
    if (existing >= 0) ::close(existing);
    if (processAlive(owner_pid))
      throw LinkError("another nacelle-rt (pid " + std::to_string(owner_pid) + ") runs as '" +
                      name + "'; choose another --name");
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
  ::close(fd);
  new (segment_) Segment();
  SegmentHeader& h = segment_->header;
  h.abi_version = kAbiVersion;
  h.layout_size = sizeof(Segment);
  h.robot = robot;
  h.period_ns = period_ns;
  h.rt_pid = ::getpid();
  h.telemetry_slots = kTelemetrySlots;
  h.magic.store(kMagic, std::memory_order_release);
}

SegmentOwner::~SegmentOwner() {
  if (segment_ != nullptr) {
    segment_->header.magic.store(0, std::memory_order_release);
    ::munmap(segment_, sizeof(Segment));
  }
  ::shm_unlink(path_.c_str());
}

SegmentClient::SegmentClient(const std::string& name, std::uint32_t expected_abi)
    : path_(segmentPath(name)) {
  const int fd = ::shm_open(path_.c_str(), O_RDWR, 0);
  if (fd < 0) {
    if (errno == ENOENT) throw LinkError("no nacelle-rt runs as '" + name + "' (no " + path_ + ")");
    throw LinkError(systemError("cannot open " + path_));
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    ::close(fd);
    throw LinkError(systemError("cannot inspect " + path_));
  }
  if (info.st_uid != ::geteuid()) {
    ::close(fd);
    throw LinkError(path_ + " belongs to uid " + std::to_string(info.st_uid) + ", not to us (uid " +
                    std::to_string(::geteuid()) + "): refusing to attach");
  }
  if ((info.st_mode & 077) != 0) {
    ::close(fd);
    throw LinkError(path_ + " is readable or writable by others (mode " +
                    std::to_string(info.st_mode & 0777) + "): refusing to attach");
  }
  if (static_cast<std::size_t>(info.st_size) < sizeof(SegmentHeader)) {
    ::close(fd);
    throw LinkError(path_ + " is too small to be a Nacelle segment");
  }
  // Read the header alone first: a segment of another ABI may have another size.
  void* head = ::mmap(nullptr, sizeof(SegmentHeader), PROT_READ, MAP_SHARED, fd, 0);
  if (head == MAP_FAILED) {
    ::close(fd);
    throw LinkError(systemError("cannot map " + path_));
  }
  const auto* h = static_cast<const SegmentHeader*>(head);
  const std::uint64_t magic = h->magic.load(std::memory_order_acquire);
  const std::uint32_t abi = h->abi_version, size = h->layout_size;
  ::munmap(head, sizeof(SegmentHeader));
  std::string problem;
  if (magic != kMagic)
    problem = path_ + " is not a ready Nacelle segment (bad magic; nacelle-rt starting or gone?)";
  else if (abi != expected_abi)
    problem = path_ + " speaks link ABI " + std::to_string(abi) + ", this program speaks " +
              std::to_string(expected_abi) + ": use matching builds of nacelle-rt and its clients";
  else if (size != sizeof(Segment) || static_cast<std::size_t>(info.st_size) < sizeof(Segment))
    problem = path_ + " has layout size " + std::to_string(size) + ", this program expects " +
              std::to_string(sizeof(Segment));
  if (!problem.empty()) {
    ::close(fd);
    throw LinkError(problem);
  }
  try {
    segment_ = mapSegment(fd, path_);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

SegmentClient::~SegmentClient() {
  if (segment_ != nullptr) ::munmap(segment_, sizeof(Segment));
}

bool SegmentClient::rtAlive() const {
  return segment_->header.magic.load(std::memory_order_acquire) == kMagic &&
         processAlive(segment_->header.rt_pid);
}

}  // namespace nacelle::link
