// SPDX-License-Identifier: GPL-3.0-or-later
// The robots nacelle-rt and the `nacelle` HAL component can host: Nacelle's own, one line each,
// and any a program built on the RT host registers before it runs (a lab's robot, the tests').
#include <vector>

#include "host/archi_module.hpp"
#include "host/dextar_module.hpp"
#include "host/robot_module.hpp"

namespace nacelle::host {
namespace {

std::vector<const RobotModule*>& registry() {
  static std::vector<const RobotModule*> robots{
      &kArchiModule,
      &kDextarModule,
  };
  return robots;
}

}  // namespace

void registerRobotModule(const RobotModule& robot) {
  if (findRobotModule(robot.name) == nullptr) registry().push_back(&robot);
}

std::span<const RobotModule* const> robotModules() noexcept {
  return registry();
}

const RobotModule* findRobotModule(std::string_view name) noexcept {
  for (const RobotModule* m : registry())
    if (m->name == name) return m;
  return nullptr;
}

std::string robotModuleNames(std::string_view separator) {
  std::string out;
  for (const RobotModule* m : registry()) {
    if (!out.empty()) out += separator;
    out += m->name;
  }
  return out;
}

}  // namespace nacelle::host
