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

void ColumnEnvelope::trimBefore(double t) {
  while (!columns_.empty() && static_cast<double>(columns_.front().index + 1) * width_ <= t) {
    samples_ -= columns_.front().samples;
    columns_.pop_front();
    ++revision_;
  }
}

}  // namespace nacelle::ui
