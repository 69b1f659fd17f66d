// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/direction_check.hpp"

#include <cmath>

#include "units/angles.hpp"

namespace nacelle::ui {

DirectionMark nextDirectionMark(DirectionMark previous, double change, double threshold) {
  if (change > threshold) return DirectionMark::kGrows;
  if (change < -threshold) return DirectionMark::kShrinks;
  return previous;
}

DirectionCheck::DirectionCheck(link::RobotKind robot) : robot_(robot) {}

void DirectionCheck::update(const std::array<double, 4>& sample) {
  const bool dextar = robot_ == link::RobotKind::kDextar;
  for (std::size_t i = 0; i < drives(); ++i) {
    // Telemetry carries metres (ARCHI's carriages) and radians (DexTAR's motors).
    const double q = sample[i];
    if (!std::isfinite(q)) continue;  // a bad reading is the machine's fault to report
    position_[i] = dextar ? units::degrees(q) : 1e3 * q;
  }
  if (!started_) {
    start_ = position_;
    marks_.fill(DirectionMark::kNotYet);
    started_ = true;
    return;
  }
  for (std::size_t i = 0; i < drives(); ++i)
    marks_[i] = nextDirectionMark(marks_[i], change(i), threshold());
}

}  // namespace nacelle::ui
