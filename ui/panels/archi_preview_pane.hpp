// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's program preview in the console: every strategy's predicted drive forces plotted
// over program time with the limit drawn, each move's predicted peaks beside it, and the
// answer to "which strategy keeps every step under the limit". GUI thread.

#include "panels/program_preview_pane.hpp"
#include "robots/archi/archi_dynamics.hpp"

class QCustomPlot;

namespace nacelle::ui {

class ArchiPreviewPane final : public ProgramPreviewPane {
 public:
  /// The plot is a child of `parent`.
  ArchiPreviewPane(const archi::ArchiModel& model, QWidget* parent);

  ProgramCheck check(const program::Program& program, const RtConnection& rt) override;
  QWidget* widget() override;
  ProgramTerms terms() const override;

 private:
  void plot(const program::ProgramPreview& preview);

  archi::ArchiDynamics dynamics_;
  QCustomPlot* plot_;
};

}  // namespace nacelle::ui
