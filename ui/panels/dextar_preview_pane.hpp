// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's program preview in the console: each move's and crossing's predicted peak motor
// torque beside it, and the program's peak against the torque limit. No force distribution
// to compare, so no plot. GUI thread.

#include "control/five_bar_controller.hpp"
#include "panels/program_preview_pane.hpp"

namespace nacelle::ui {

class DextarPreviewPane final : public ProgramPreviewPane {
 public:
  DextarPreviewPane(const five_bar::FiveBarModel& model,
                    const control::FiveBarControlSettings& control);

  ProgramCheck check(const program::Program& program, const RtConnection& rt) override;
  ProgramTerms terms() const override;

 private:
  control::FiveBarController five_bar_;
};

}  // namespace nacelle::ui
