// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/dextar_preview_pane.hpp"

#include "program/dextar_program_preview.hpp"

namespace nacelle::ui {

using program::StepKind;

DextarPreviewPane::DextarPreviewPane(const five_bar::FiveBarModel& model,
                                     const control::FiveBarControlSettings& control)
    : five_bar_(model, control) {}

ProgramCheck DextarPreviewPane::check(const program::Program& program, const link::Status& s) {
  const five_bar::Point start(s.pose[0], s.pose[1]);
  ProgramCheck c;
  c.from = archi::Pose(s.pose[0], s.pose[1], 0.0);
  // The singular zone nacelle-rt reports, or the configuration's before it has.
  trajectory::FiveBarCheckLimits limits;
  limits.zone = s.alpha * s.epsilon > 0.0
                    ? s.alpha * s.epsilon
                    : five_bar_.settings().alpha * five_bar_.settings().epsilon;
  const program::DextarProgramPreview v =
      program.steps.empty() ? program::DextarProgramPreview{}
                            : program::previewDextarProgram(program, five_bar_, start,
                                                            s.assembly_mode >= 0 ? 1 : -1, limits);
  static_cast<program::ProgramVerdict&>(c.preview) = v;
  c.predicted.assign(program.steps.size(), QString());
  for (const program::DextarStepPreview& sp : v.steps) {
    if (sp.pass != 1) continue;
    c.predicted[static_cast<std::size_t>(sp.step - 1)] =
        sp.kind == StepKind::kMove || sp.kind == StepKind::kCrossing
            ? QString("%1 (motor %2)").arg(sp.peak_torque, 0, 'f', 2).arg(sp.peak_motor + 1)
            : QString();
  }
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

}  // namespace nacelle::ui
