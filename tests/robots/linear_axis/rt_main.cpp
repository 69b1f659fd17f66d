// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt with the linear axis registered: the RT host's one registration line.
#include "linear_axis_module.hpp"
#include "rt/rt_host.hpp"

int main(int argc, char** argv) {
  nacelle::host::registerRobotModule(nacelle::linear_axis::kLinearAxisModule);
  return nacelle::rt_app::runRtHost(argc, argv);
}
