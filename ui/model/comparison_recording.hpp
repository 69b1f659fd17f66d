// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a comparison's figure is drawn from: each run's forces and null-space projections of
// all three strategies, from a little before its measured move to a little after, kept as the
// samples come (a comparison lasts longer than the live plots' window, so by its end they no
// longer hold the first run). GUI thread.

#include <cstddef>
#include <deque>
#include <vector>

#include "telemetry/archi_channels.hpp"

namespace nacelle::ui {

class ComparisonRecording {
 public:
  /// Each run from this long before its measured move to this long after (s).
  static constexpr double kLeadIn = 0.2, kTrail = 0.3;
  /// A run longer than this (a long custom move) is cut: ~4 MB, 10 s at 2 kHz.
  static constexpr std::size_t kMaxRunSamples = 20000;

  struct Sample {
    double time;
    double force[3][4], null[3][4];  ///< by strategy and drive
  };
  struct Run {
    double begin = -1.0, end = -1.0;  ///< telemetry time of the measured move; < 0 unseen
    std::vector<Sample> samples;      ///< the move, a little before and after
    bool truncated = false;
  };

  /// Forgets every run: a new comparison.
  void clear();
  /// One telemetry sample of the comparison: its record, at `time` (s).
  void add(const telemetry::ArchiRecord& s, double time);
  const Run& run(int k) const { return runs_[k]; }
  /// Every run seen and the last one's trail recorded: its telemetry comes after nacelle-rt
  /// says the comparison is done, so a figure drawn at that word cuts the last run short.
  bool complete() const { return runs_[2].begin >= 0.0 && trailing_run_ < 0; }

 private:
  Run runs_[3];
  std::deque<Sample> lead_in_;  ///< the last moments, for the start of the next run
  int trailing_run_ = -1;       ///< the run whose end is still being recorded
};

}  // namespace nacelle::ui
