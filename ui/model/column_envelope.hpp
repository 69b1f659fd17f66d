// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One telemetry channel reduced to what a plot's pixel columns can show. Time is cut into
// columns of a fixed width, aligned to multiples of it; each keeps the minimum, maximum, first
// and last value of its samples, updated as samples arrive. A plot draws the columns, so a
// replot costs O(columns), however many samples the window holds, and every extreme of the raw
// data is still drawn. No widget code: plots only read it. GUI thread.

#include <cstdint>
#include <deque>

namespace nacelle::ui {

class ColumnEnvelope {
 public:
  struct Column {
    std::int64_t index = 0;  ///< floor(t / width): the column covers [index, index + 1) · width
    double min = 0.0, max = 0.0, first = 0.0, last = 0.0;  ///< of its finite samples
    double t_first = 0.0, t_last = 0.0;                    ///< s
    std::uint32_t samples = 0;
    bool gap_before = false;  ///< samples were missed between the previous column and this one
  };

  explicit ColumnEnvelope(double column_seconds = 0.005) : width_(column_seconds) {}

  /// Forgets everything and cuts time into columns of this width (s).
  void reset(double column_seconds);
  double columnSeconds() const { return width_; }

  /// One sample; times never decrease. A non-finite value counts as a gap.
  void append(double t, double value);
  /// Samples were missed: the next one is drawn disconnected from the last.
  void appendGap() { gap_pending_ = true; }
  /// Drops the columns that end before `t`.
  void trimBefore(double t);
  void clear();

  const std::deque<Column>& columns() const { return columns_; }
  /// The column nearest to time `t` (s), within `tolerance` s of its samples; null if none.
  const Column* nearest(double t, double tolerance) const;
  /// Samples held in the columns.
  std::uint64_t samples() const { return samples_; }
  /// Bumped by every change: a plot redraws only when it moved.
  std::uint64_t revision() const { return revision_; }

 private:
  double width_;
  std::deque<Column> columns_;
  std::uint64_t samples_ = 0, revision_ = 0;
  bool gap_pending_ = false;
};

}  // namespace nacelle::ui
