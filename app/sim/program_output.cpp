// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/program_output.hpp"

#include <cstdio>
#include <stdexcept>

#include "sim/number_list.hpp"
#include "sim/output_options.hpp"

namespace nacelle::sim {

ProgramOutputDirs prepareProgramOutput(const ProgramOptions& o) {
  ProgramOutputDirs dirs;
  if (!o.csv_dir.empty()) dirs.csv = prepareDir(o.csv_dir, "--csv");
  if (!o.plots_dir.empty()) dirs.plots = prepareDir(o.plots_dir, "--plots");
  return dirs;
}

void renderProgramFigure(const std::function<void()>& draw) {
  const OffscreenGui gui;
  try {
    draw();
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--plots: ") + e.what());
  }
}

void refuseProgram(const ProgramOptions& o, const std::string& problem) {
  if (!o.json) std::fprintf(stderr, "nacelle-sim: program refused: %s\n", problem.c_str());
  throw ExitCode(3);
}

}  // namespace nacelle::sim
