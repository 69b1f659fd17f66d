// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt: the real-time control process, for every robot of Nacelle's registry.
#include "rt/rt_host.hpp"

int main(int argc, char** argv) {
  return nacelle::rt_app::runRtHost(argc, argv);
}
