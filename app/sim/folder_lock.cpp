// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sim/number_list.hpp"

namespace nacelle::sim {

FolderLock::FolderLock(const std::filesystem::path& dir, const std::string& what) {
  const std::filesystem::path file = dir / ".nacelle-sim.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw UsageError(what + ": cannot open " + file.string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char holder[32] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK)
      throw UsageError(what + ": cannot lock " + file.string() + ": " + std::strerror(error));
    std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "?";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw UsageError(what + ": another nacelle-sim (pid " + pid + ") is writing into " +
                     dir.string() + ": wait for it to end, or give another folder");
  }
  // Who holds it, for the refusal above; the lock itself is the flock, not this text.
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // The pid is only for the message: a lock without it still excludes.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace nacelle::sim
