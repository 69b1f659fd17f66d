// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A program's preview as the command-line tools print it: one JSON object, or a table per
// step and strategy. Shared by nacelle-sim (check/run program) and nacelle-ctl (program).

#include <nlohmann/json.hpp>

#include "program/dextar_program_preview.hpp"
#include "program/program.hpp"
#include "program/program_preview.hpp"

namespace nacelle::report {

/// {"ok", "problem", "failed_step", "failed_time", "duration", "repeat", "force_limit",
///  "steps": [{"step", "pass", "kind", "start", "duration", "runs_with", "from", "to",
///  "predicted": {strategy: {peak_force, rms_force, peak_time, peak_drive, margin,
///  within_limit}}}], "total": {"predicted": …}, "within_limit": [strategy]}
nlohmann::json previewJson(const program::Program& program, const program::ProgramPreview& preview);

/// The same as a table on stdout.
void printPreview(const program::ProgramPreview& preview);

/// A DexTAR program's preview: {"robot", "ok", "problem", "failed_step", "failed_time",
/// "duration", "repeat", "torque_limit", "steps": [{"step", "pass", "kind", "start",
/// "duration", "from", "to", "predicted": {"peak_torque", "peak_motor"}}],
/// "total": {"predicted": {"peak_torque", "peak_motor", "margin"}}}
nlohmann::json previewJson(const program::Program& program,
                           const program::DextarProgramPreview& preview);
void printPreview(const program::DextarProgramPreview& preview);

}  // namespace nacelle::report
