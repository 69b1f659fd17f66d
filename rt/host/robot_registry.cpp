// SPDX-License-Identifier: GPL-3.0-or-later
// The robots nacelle-rt and the `nacelle` HAL component can host: one line each.
#include <array>

#include "host/archi_module.hpp"
#include "host/dextar_module.hpp"
#include "host/robot_module.hpp"

namespace nacelle::host {
namespace {

const std::array<const RobotModule*, 2> kRobots{
    &kArchiModule,
    &kDextarModule,
};

}  // namespace

std::span<const RobotModule* const> robotModules() noexcept {
  return kRobots;
}

const RobotModule* findRobotModule(std::string_view name) noexcept {
  for (const RobotModule* m : kRobots)
    if (m->name == name) return m;
  return nullptr;
}

std::string robotModuleNames(std::string_view separator) {
  std::string out;
  for (const RobotModule* m : kRobots) {
    if (!out.empty()) out += separator;
    out += m->name;
  }
  return out;
}

}  // namespace nacelle::host
