// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/strategy_window.hpp"

#include <array>

#include "distribution/force_figures.hpp"

namespace nacelle::ui {

void StrategyWindow::setOverCurrentMove(bool over_move) {
  over_move_ = over_move;
  kept_.clear();
}

void StrategyWindow::clear() {
  kept_.clear();
  previous_state_ = 0;
}

void StrategyWindow::add(std::uint32_t state, double time, const telemetry::ArchiRecord& r) {
  // Over the current move: start afresh when a motion begins.
  const auto moving = static_cast<std::uint32_t>(link::MachineState::kMoving);
  if (over_move_ && state == moving && previous_state_ != moving) kept_.clear();
  previous_state_ = state;
  if (over_move_ && state != moving && !kept_.empty()) return;  // keep the last move's figures
  Kept k{time, {}};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) k.forces[j][i] = r.strategy_forces[j][i];
  kept_.push_back(k);
  applied_ = r.strategy;
  while (!over_move_ && !kept_.empty() && kept_.front().time < kept_.back().time - span_)
    kept_.pop_front();
}

StrategyWindow::Figures StrategyWindow::figures() const {
  Figures f;
  if (kept_.empty()) return f;
  std::array<distribution::ForceFigures<4>, 3> by_strategy;
  for (const Kept& k : kept_)
    for (int j = 0; j < 3; ++j) by_strategy[j].add(k.forces[j]);
  for (int j = 0; j < 3; ++j) {
    f.peak[j] = by_strategy[j].peak();
    f.rms[j] = by_strategy[j].rms();
    for (int i = 0; i < 4; ++i) f.per_drive[j][i] = by_strategy[j].peakPerDrive()[i];
  }
  return f;
}

}  // namespace nacelle::ui
