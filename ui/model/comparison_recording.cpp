// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/comparison_recording.hpp"

namespace nacelle::ui {

void ComparisonRecording::clear() {
  for (Run& run : runs_) run = Run{};
  lead_in_.clear();
  trailing_run_ = -1;
}

void ComparisonRecording::add(const telemetry::ArchiRecord& s, double time) {
  Sample f{};
  f.time = time;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i) {
      f.force[k][i] = s.strategy_forces[k][i];
      f.null[k][i] = s.strategy_null[k][i];
    }
  const int run =
      s.comparison_run >= 1 && s.comparison_run <= 3 ? static_cast<int>(s.comparison_run) - 1 : -1;
  if (run >= 0) {
    Run& r = runs_[run];
    if (r.begin < 0.0) {
      r.begin = time;
      r.samples.assign(lead_in_.begin(), lead_in_.end());
    }
    r.end = time;
    trailing_run_ = run;
  }
  if (trailing_run_ >= 0 && time > runs_[trailing_run_].end + kTrail) trailing_run_ = -1;
  if (trailing_run_ >= 0) {
    Run& r = runs_[trailing_run_];
    if (r.samples.size() < kMaxRunSamples)
      r.samples.push_back(f);
    else
      r.truncated = true;
  }
  lead_in_.push_back(f);
  while (lead_in_.front().time < time - kLeadIn) lead_in_.pop_front();
}

}  // namespace nacelle::ui
