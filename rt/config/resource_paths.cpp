#include "config/resource_paths.hpp"

#include <cstdlib>

namespace nacelle::config {

std::filesystem::path resourceDir() {
  if (const char* dir = std::getenv("NACELLE_RESOURCE_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  return NACELLE_RESOURCE_DIR;
}

std::filesystem::path defaultRobotConfig(const std::string& robot) {
  return resourceDir() / "robots" / (robot + ".yaml");
}

}  // namespace nacelle::config
