// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/program_options.hpp"

#include "config/program_file.hpp"
#include "sim/number_list.hpp"

namespace nacelle::sim {

void addProgramOptions(CLI::App& c, ProgramOptions& o, const char* strategy_help,
                       const char* strategy_default) {
  addRobotOptions(c, o.robot);
  c.add_option("file", o.file, "The program (YAML, format: nacelle-program)")->required();
  c.add_option("--from", o.from,
               "Start pose X,Y,THETA (default the paper's start); DexTAR X,Y (default P0)");
  c.add_option("--strategy", o.strategy, strategy_help)->default_val(strategy_default);
  c.add_option("--preload", o.preload, "Two-arm preload (N; default the config's)");
  c.add_option("--limit", o.limit, "The force limit to report against (N; default the drives')");
  c.add_flag("--json", o.json, "Print one JSON object");
  c.add_option("--csv", o.csv_dir,
               "Write preview.csv (every strategy's predicted forces) and, when run, one CSV per "
               "measured move into DIR");
  c.add_option("--plots", o.plots_dir, "Render program-preview.png into DIR");
}

program::Program loadProgramFile(const ProgramOptions& o, const std::string& robot) {
  try {
    return config::loadProgram(o.file, robot);
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("program: ") + e.what());
  }
}

}  // namespace nacelle::sim
