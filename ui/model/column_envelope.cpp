// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/column_envelope.hpp"

#include <cmath>

namespace nacelle::ui {

void ColumnEnvelope::reset(double column_seconds) {
  width_ = column_seconds;
  clear();
}

void ColumnEnvelope::clear() {
  columns_.clear();
  samples_ = 0;
  gap_pending_ = false;
  ++revision_;
}

void ColumnEnvelope::append(double t, double value) {
  if (!std::isfinite(value) || !std::isfinite(t)) {
    gap_pending_ = true;
    return;
  }
  ++revision_;
  ++samples_;
  const auto index = static_cast<std::int64_t>(std::floor(t / width_));
  if (columns_.empty() || index != columns_.back().index || gap_pending_) {
    Column c;
    c.index = index;
    c.min = c.max = c.first = c.last = value;
    c.t_first = c.t_last = t;
    c.samples = 1;
    c.gap_before = gap_pending_ && !columns_.empty();
    gap_pending_ = false;
    columns_.push_back(c);
    return;
  }
  Column& c = columns_.back();
  if (value < c.min) c.min = value;
  if (value > c.max) c.max = value;
  c.last = value;
  c.t_last = t;
  ++c.samples;
}

const ColumnEnvelope::Column* ColumnEnvelope::nearest(double t, double tolerance) const {
  if (columns_.empty()) return nullptr;
  // Columns are in time order: the first that ends at or after t, or the one before it.
  std::size_t low = 0, high = columns_.size();
  while (low < high) {
    const std::size_t mid = (low + high) / 2;
    if (columns_[mid].t_last < t)
      low = mid + 1;
    else
      high = mid;
  }
  const auto distance = [t](const Column& c) {
    return t < c.t_first ? c.t_first - t : t > c.t_last ? t - c.t_last : 0.0;
  };
  const Column* best = nullptr;
  for (std::size_t k : {low, low - 1}) {  // low - 1 wraps past 0: caught by the bound
    if (k >= columns_.size()) continue;
    if (best == nullptr || distance(columns_[k]) < distance(*best)) best = &columns_[k];
  }
  return best != nullptr && distance(*best) <= tolerance ? best : nullptr;
}

void ColumnEnvelope::trimBefore(double t) {
  while (!columns_.empty() && static_cast<double>(columns_.front().index + 1) * width_ <= t) {
    samples_ -= columns_.front().samples;
    columns_.pop_front();
    ++revision_;
  }
}

}  // namespace nacelle::ui
