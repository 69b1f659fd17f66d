// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-rt's whole program, for its main() and for a program that hosts another robot module
// the same way (it registers the module, then calls this): the command line, the robot's
// machine on its simulated drives, the RT loop, the house-keeping thread, the exit status.

namespace nacelle::rt_app {

int runRtHost(int argc, char** argv);

}  // namespace nacelle::rt_app
