// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/dextar_preview_pane.hpp"

#include <vector>

#include "connection/rt_connection.hpp"
#include "program/dextar_program_preview.hpp"

namespace nacelle::ui {

using program::StepKind;

DextarPreviewPane::DextarPreviewPane(const five_bar::FiveBarModel& model,
                                     const control::FiveBarControlSettings& control)
    : five_bar_(model, control) {}

ProgramCheck DextarPreviewPane::check(const program::Program& program, const RtConnection& rt) {
  const link::Status& s = rt.status();
  const five_bar::Point start(s.pose[0], s.pose[1]);
  ProgramCheck c;
  c.from = planar::Pose(s.pose[0], s.pose[1], 0.0);
  // The singular zone nacelle-rt reports, or the configuration's before it has.
  trajectory::FiveBarCheckLimits limits;
  const double zone = rt.setting("alpha") * rt.setting("epsilon");
  limits.zone = zone > 0.0 ? zone : five_bar_.settings().alpha * five_bar_.settings().epsilon;
  const program::DextarProgramPreview v =
      program.steps.empty()
          ? program::DextarProgramPreview{}
          : program::previewDextarProgram(program, five_bar_, start,
                                          rt.setting("assembly_mode") < 0.0 ? -1 : 1, limits);
  static_cast<program::ProgramVerdict&>(c.preview) = v;
  // The largest over the passes, as the measured peak beside it (see the ARCHI pane).
  c.predicted.assign(program.steps.size(), QString());
  std::vector<const program::DextarStepPreview*> largest(program.steps.size(), nullptr);
  for (const program::DextarStepPreview& sp : v.steps) {
    if (sp.kind != StepKind::kMove && sp.kind != StepKind::kCrossing) continue;
    const program::DextarStepPreview*& best = largest[static_cast<std::size_t>(sp.step - 1)];
    if (best == nullptr || sp.peak_torque > best->peak_torque) best = &sp;
  }
  for (std::size_t row = 0; row < largest.size(); ++row)
    if (largest[row] != nullptr)
      c.predicted[row] = QString("%1 (motor %2)")
                             .arg(largest[row]->peak_torque, 0, 'f', 2)
                             .arg(largest[row]->peak_motor + 1);
  if (program.steps.empty()) {
    c.verdict = "no steps: teach a move, or open a program";
    c.tone = MessageLine::Tone::kPlain;
  } else if (!v.ok) {
    c.verdict = QString("refused: %1").arg(QString::fromStdString(v.problem));
    c.tone = MessageLine::Tone::kWarning;
  } else {
    c.verdict = QString("%1 s · peak %2 of %3 N·m (margin %4)")
                    .arg(v.duration, 0, 'f', 1)
                    .arg(v.peak_torque, 0, 'f', 2)
                    .arg(v.torque_limit, 0, 'f', 1)
                    .arg(v.margin, 0, 'f', 2);
    c.tone = MessageLine::Tone::kPlain;
  }
  return c;
}

ProgramTerms DextarPreviewPane::terms() const {
  ProgramTerms t;
  t.robot = "dextar";
  t.rotates = false;  // the platform is a point
  t.strategies = false;
  t.crossings = true;
  t.peak_of = "motor torque";
  t.peak_unit = "N·m";
  t.peak_decimals = 2;
  t.command_channels = {"torque1", "torque2"};
  t.draws_path = false;
  return t;
}

}  // namespace nacelle::ui
