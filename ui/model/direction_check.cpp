// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/direction_check.hpp"

#include <algorithm>
#include <cmath>

namespace nacelle::ui {

DirectionMark nextDirectionMark(DirectionMark previous, double change, double threshold) {
  if (change > threshold) return DirectionMark::kGrows;
  if (change < -threshold) return DirectionMark::kShrinks;
  return previous;
}

DirectionCheck::DirectionCheck(std::size_t drives, double scale, const char* unit, double threshold)
    : drives_(std::min<std::size_t>(drives, 4)),
      scale_(scale),
      unit_(unit),
      threshold_(threshold) {}

void DirectionCheck::update(const std::array<double, 4>& sample) {
  for (std::size_t i = 0; i < drives(); ++i) {
    // Telemetry carries SI: metres (ARCHI's carriages), radians (DexTAR's motors).
    const double q = sample[i];
    if (!std::isfinite(q)) continue;  // a bad reading is the machine's fault to report
    position_[i] = scale_ * q;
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
