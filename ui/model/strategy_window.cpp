// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/strategy_window.hpp"

#include <algorithm>
#include <cmath>

namespace nacelle::ui {

void StrategyWindow::setActive(bool active) {
  active_ = active;
  if (!active) clear();
}

void StrategyWindow::setOverCurrentMove(bool over_move) {
  over_move_ = over_move;
  kept_.clear();
}

void StrategyWindow::clear() {
  kept_.clear();
  previous_state_ = 0;
}

void StrategyWindow::add(const link::TelemetrySample& s) {
  if (!active_) return;
  // Over the current move: start afresh when a motion begins.
  const auto moving = static_cast<std::uint32_t>(link::MachineState::kMoving);
  if (over_move_ && s.state == moving && previous_state_ != moving) kept_.clear();
  previous_state_ = s.state;
  if (over_move_ && s.state != moving && !kept_.empty()) return;  // keep the last move's figures
  Kept k{s.time, {}, {}};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) k.abs[j][i] = std::abs(s.strategy_forces[j][i]);
    k.sum_squares[j] = s.strategy_norm2[j] * s.strategy_norm2[j];
  }
  kept_.push_back(k);
  applied_ = s.strategy;
  while (!over_move_ && !kept_.empty() && kept_.front().time < kept_.back().time - span_)
    kept_.pop_front();
}

StrategyWindow::Figures StrategyWindow::figures() const {
  Figures f;
  if (kept_.empty()) return f;
  for (const Kept& k : kept_)
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 4; ++i) {
        f.per_drive[j][i] = std::max(f.per_drive[j][i], k.abs[j][i]);
        f.peak[j] = std::max(f.peak[j], k.abs[j][i]);
      }
      f.rms[j] += k.sum_squares[j];
    }
  for (double& rms : f.rms) rms = std::sqrt(rms / (4.0 * static_cast<double>(kept_.size())));
  return f;
}

}  // namespace nacelle::ui
