// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-sim: Nacelle's core on virtual time, from the command line.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "licence.hpp"
#include "sim/archi_commands.hpp"
#include "sim/calibrate_commands.hpp"
#include "sim/identify_commands.hpp"
#include "sim/number_list.hpp"
#include "sim/program_commands.hpp"
#include "sim/run_commands.hpp"
#include "sim/study_commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"nacelle-sim: headless experiments and scripting for Nacelle's robots"};
  app.set_version_flag("--version", "nacelle-sim " NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  app.require_subcommand(1);
  nacelle::sim::addArchiCommands(app);
  nacelle::sim::addRunCommands(app);
  nacelle::sim::addProgramCommands(app);
  nacelle::sim::addStudyCommands(app);
  nacelle::sim::addCalibrateCommands(app);
  nacelle::sim::addIdentifyCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);  // the version on stdout, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "nacelle-sim: %s\n", e.what());
    return 2;
  } catch (const nacelle::sim::ExitCode& e) {
    return e.code;
  } catch (const nacelle::sim::UsageError& e) {
    std::fprintf(stderr, "nacelle-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nacelle-sim: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
