// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "config/config_error.hpp"

namespace nacelle::config {

std::string readTextFile(const std::filesystem::path& file, const char* what) {
  const std::string name = file.string();
  if (name.empty()) throw ConfigError(std::string("no ") + what + " given (empty name)");
  // O_NONBLOCK: opening a FIFO must not wait for a writer; its type is refused just below.
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw ConfigError(name + (errno == ENOENT
                                  ? ": no such file"
                                  : std::string(": cannot be read: ") + std::strerror(errno)));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw ConfigError(name + ": not a regular file (" +
                      (S_ISDIR(info.st_mode)    ? "a folder"
                       : S_ISFIFO(info.st_mode) ? "a FIFO"
                       : S_ISCHR(info.st_mode)  ? "a device"
                                                : "not a file") +
                      "): expected a " + what);
  }
  if (static_cast<std::size_t>(info.st_size) > kMaxTextFile) {
    ::close(fd);
    throw ConfigError(name + ": " + std::to_string(info.st_size) + " bytes, more than a " + what +
                      " can be (" + std::to_string(kMaxTextFile) + ")");
  }
  std::string text(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(done);
  return text;
}

}  // namespace nacelle::config
