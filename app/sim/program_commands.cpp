// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/program_commands.hpp"

#include <memory>

#include "sim/archi_program_commands.hpp"
#include "sim/dextar_program_commands.hpp"
#include "sim/program_options.hpp"

namespace nacelle::sim {

void addProgramCommands(CLI::App& app) {
  CLI::App& check = *app.add_subcommand("check", "Check without running anything");
  check.require_subcommand(1);
  CLI::App& run = *app.get_subcommand("run");
  auto checked = std::make_shared<ProgramOptions>();
  CLI::App* c = check.add_subcommand(
      "program",
      "Check a trajectory program along its whole path and preview every strategy's "
      "drive forces (nothing moves); exit 3 when refused");
  addProgramOptions(*c, *checked, "The strategy in use at the start: two-arm, min-2, min-inf",
                    "min-2");
  c->callback([checked] {
    if (checked->robot.robot == "dextar")
      checkDextarProgram(*checked);
    else
      checkArchiProgram(*checked);
  });

  auto ran = std::make_shared<ProgramOptions>();
  CLI::App* r = run.add_subcommand(
      "program", "Run a trajectory program on the simulated robot: measured beside predicted");
  addProgramOptions(*r, *ran,
                    "Who drives: all (each strategy the whole program), program (its own strategy "
                    "steps), or one strategy",
                    "all");
  r->callback([ran] {
    if (ran->robot.robot == "dextar")
      runDextarProgram(*ran);
    else
      runArchiProgram(*ran);
  });
}

}  // namespace nacelle::sim
