// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/resource_paths.hpp"

#include <cstdlib>
#include <system_error>

namespace nacelle::config {
namespace {

/// The folder of the running program (/proc/self/exe), empty if it cannot be read.
std::filesystem::path programDir() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::filesystem::path resourceDir() {
  if (const char* dir = std::getenv("NACELLE_RESOURCE_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  // Installed: <prefix>/bin/nacelle-* beside <prefix>/share/nacelle. Found from the program's
  // own place, so a staged (DESTDIR) or relocated install works as well as /usr.
  if (const std::filesystem::path bin = programDir(); !bin.empty()) {
    const std::filesystem::path installed = bin.parent_path() / "share" / "nacelle";
    std::error_code error;
    if (std::filesystem::is_directory(installed / "robots", error)) return installed;
  }
  return NACELLE_RESOURCE_DIR;  // a build tree: the source tree's resources
}

std::filesystem::path defaultRobotConfig(const std::string& robot) {
  return resourceDir() / "robots" / (robot + ".yaml");
}

}  // namespace nacelle::config
