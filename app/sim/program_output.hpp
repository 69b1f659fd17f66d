// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What `check program` and `run program` print and write the same way for either robot: the
// preview (JSON or table), a refusal, the --csv and --plots folders, and a figure drawn
// offscreen.

#include <filesystem>
#include <functional>
#include <iostream>
#include <string>

#include "common/program_report.hpp"
#include "sim/program_options.hpp"

namespace nacelle::sim {

/// The folders --csv and --plots name, created before anything runs; empty when not asked.
struct ProgramOutputDirs {
  std::filesystem::path csv;
  std::filesystem::path plots;

  bool any() const { return !csv.empty() || !plots.empty(); }
};

ProgramOutputDirs prepareProgramOutput(const ProgramOptions& o);

/// Draws a figure on an offscreen GUI; a failure to write it is a UsageError on --plots.
void renderProgramFigure(const std::function<void()>& draw);

/// Either robot's preview: one JSON object with --json, else the table.
template <class Preview>
void printProgramPreview(const ProgramOptions& o, const program::Program& p,
                         const Preview& preview) {
  if (o.json)
    std::cout << report::previewJson(p, preview).dump() << '\n';
  else
    report::printPreview(preview);
}

/// Says why the program was refused (on stderr, unless --json printed it) and exits 3.
[[noreturn]] void refuseProgram(const ProgramOptions& o, const std::string& problem);

}  // namespace nacelle::sim
