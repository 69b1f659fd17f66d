// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/name_lock.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "link/segment.hpp"

namespace nacelle::link {
namespace {

/// The abstract address of `name` (a leading NUL: no file anywhere) and its length.
socklen_t lockAddress(const std::string& name, sockaddr_un& address) {
  address = {};
  address.sun_family = AF_UNIX;
  const std::string tag = "nacelle-rt" + segmentPath(name);  // "nacelle-rt/nacelle-NAME"
  std::memcpy(address.sun_path + 1, tag.data(), tag.size());
  return static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + tag.size());
}

}  // namespace

NameLock::NameLock(const std::string& name) {
  sockaddr_un address;
  const socklen_t length = lockAddress(name, address);
  socket_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (socket_ < 0)
    throw LinkError(std::string("cannot make the name lock's socket: ") + std::strerror(errno));
  if (::bind(socket_, reinterpret_cast<const sockaddr*>(&address), length) != 0) {
    const int error = errno;
    ::close(socket_);
    socket_ = -1;
    if (error == EADDRINUSE) {
      const std::int32_t pid = holder(name);
      if (pid > 0 && processStopped(pid))
        throw LinkError("nacelle-rt pid " + std::to_string(pid) + " holds '" + name +
                        "' but is stopped (SIGSTOP?) and may resume: end it (kill -CONT, then "
                        "kill) or choose another --name");
      throw LinkError("another nacelle-rt" +
                      (pid > 0 ? " (pid " + std::to_string(pid) + ")" : std::string()) +
                      " runs as '" + name + "'; choose another --name");
    }
    throw LinkError("cannot take the name '" + name + "': " + std::strerror(error));
  }
  // Listening lets a process that finds the name taken ask who holds it (SO_PEERCRED). Each
  // asker's connection waits in the queue until dismissCallers() takes it: a deep queue, so
  // that a stopped RT (which dismisses nobody) is still named to the many that ask.
  ::listen(socket_, 128);
  // Non-blocking: dismissCallers() must never wait for a caller.
  ::fcntl(socket_, F_SETFL, ::fcntl(socket_, F_GETFL) | O_NONBLOCK);
}

NameLock::~NameLock() {
  if (socket_ >= 0) ::close(socket_);
}

void NameLock::dismissCallers() {
  if (socket_ < 0) return;
  for (int n = 0; n < 1024; ++n) {
    const int caller = ::accept4(socket_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (caller < 0) return;
    ::close(caller);
  }
}

std::int32_t NameLock::holder(const std::string& name) {
  sockaddr_un address;
  const socklen_t length = lockAddress(name, address);
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (probe < 0) return 0;
  std::int32_t pid = 0;
  if (::connect(probe, reinterpret_cast<const sockaddr*>(&address), length) == 0) {
    ucred credentials{};
    socklen_t size = sizeof credentials;
    if (::getsockopt(probe, SOL_SOCKET, SO_PEERCRED, &credentials, &size) == 0)
      pid = credentials.pid;
  }
  ::close(probe);
  return pid;
}

}  // namespace nacelle::link
