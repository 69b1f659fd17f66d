// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the program panel asks of a robot's preview: check the program from where the robot
// rests and say it in the panel's words (the step table's predictions, the verdict line), and
// the preview's own widget if it has one. ARCHI's and DexTAR's previews differ in everything
// else. GUI thread.

#include <QString>
#include <optional>
#include <vector>

#include "link/link_layout.hpp"
#include "panels/program_terms.hpp"
#include "program/program.hpp"
#include "program/program_preview.hpp"
#include "widgets/message_line.hpp"

class QWidget;

namespace nacelle::ui {

class RtConnection;

struct ProgramCheck {
  /// What Run and the highlight need, in the ARCHI preview's terms (DexTAR's: its verdict).
  program::ProgramPreview preview;
  archi::Pose from = archi::Pose::Zero();  ///< where it was previewed from (DexTAR: θ 0)
  std::vector<QString> predicted;          ///< by row: the prediction beside the step
  QString verdict;                         ///< the answer the operator asks
  std::optional<MessageLine::Tone> tone;   ///< the verdict's, none: as it was
};

class ProgramPreviewPane {
 public:
  virtual ~ProgramPreviewPane() = default;
  /// Checks `program` from where `rt`'s robot is, with the settings it runs (its status and
  /// its setting channels).
  virtual ProgramCheck check(const program::Program& program, const RtConnection& rt) = 0;
  /// The preview's widget for the panel to lay out (ARCHI's plot), null if none.
  virtual QWidget* widget() { return nullptr; }
  /// What the panel, its editor and its table say of this robot's programs.
  virtual ProgramTerms terms() const = 0;
};

}  // namespace nacelle::ui
