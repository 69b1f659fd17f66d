// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-ctl: command-line client of a running nacelle-rt.
//
// Exit status: 0 done; 1 the command was rejected or the motion did not complete (stopped,
// faulted, watchdog); 2 bad usage or no nacelle-rt to talk to.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "common/command_line.hpp"
#include "ctl/calibrate_command.hpp"
#include "ctl/command.hpp"
#include "ctl/compare_command.hpp"
#include "ctl/identify_command.hpp"
#include "ctl/machine_commands.hpp"
#include "ctl/motion_commands.hpp"
#include "ctl/program_command.hpp"
#include "ctl/settings_commands.hpp"
#include "ctl/status_commands.hpp"
#include "licence.hpp"
#include "link/link_client.hpp"

int main(int argc, char** argv) {
  using namespace nacelle::ctl;
  CLI::App app{"nacelle-ctl: command-line client of a running nacelle-rt"};
  app.set_version_flag("--version", "nacelle-ctl " NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_option("--name", global.name, "Instance name of nacelle-rt")->default_val("nacelle");
  app.add_flag("--json", global.json_output, "Print one JSON object");
  // `nacelle-ctl status --json` as well as `nacelle-ctl --json status`: the subcommands,
  // which inherit this, hand the options they do not know to the app.
  app.fallthrough();

  // In the order --help lists them.
  Commands commands;
  addStatusCommand(app, global, commands);
  addMachineCommands(app, global, commands);
  addMotionCommands(app, global, commands);
  addArchiSettingCommands(app, global, commands);
  addCompareCommand(app, global, commands);
  addCalibrateCommand(app, global, commands);
  addIdentifyCommand(app, global, commands);
  addDextarSettingCommands(app, global, commands);
  addSetCommand(app, global, commands);
  addProgramCommand(app, global, commands);
  addWatchCommand(app, global, commands);

  if (const auto status = nacelle::app::parseCommandLine(app, argc, argv, "nacelle-ctl"))
    return *status;

  try {
    for (const Command& command : commands)
      if (command.subcommand->parsed()) return command.run();
  } catch (const Usage& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  } catch (const nacelle::link::LinkError& e) {
    std::fprintf(stderr, "nacelle-ctl: %s\n", e.what());
    return 2;
  }
  return 2;
}
