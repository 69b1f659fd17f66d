// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The preview of an ARCHI program as a figure: each strategy's largest predicted drive force
// over program time, the force limit, and the steps marked. GUI thread (QCustomPlot); needs a
// QApplication, offscreen is fine.

#include <filesystem>
#include <string>

#include "experiment/dextar_program_experiment.hpp"
#include "program/program_preview.hpp"

namespace nacelle::ui {

/// Writes the figure to `file` (PNG); throws std::runtime_error naming it if it cannot.
void writeProgramPreviewFigure(const std::filesystem::path& file, const std::string& title,
                               const program::ProgramPreview& preview);

/// A DexTAR program run on the simulated robot: each motor's torque asked over program time,
/// the ±limit, and each step's start with its number and predicted peak.
void writeDextarProgramFigure(const std::filesystem::path& file, const std::string& title,
                              const experiment::DextarProgramRun& run,
                              const program::DextarProgramPreview& preview);

}  // namespace nacelle::ui
