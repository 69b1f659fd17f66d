// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Wake-up latency and compute time of the RT loop as fixed histograms: recording is O(1) and
// allocation-free, percentiles are read off the bins. Fine bins to 1 ms (0.25 µs), then bins
// 5 % wide to 100 s, so that a loop that is often more than 1 ms late shows its real p99, not
// its maximum.

#include <array>
#include <cmath>
#include <cstdint>

#include "link/link_layout.hpp"

namespace nacelle::loop {

class TimingHistogram {
 public:
  static constexpr int kLinearBins = 4000;                       ///< 0.25 µs each: 0–1 ms
  static constexpr double kBinWidth = 0.25;                      ///< µs
  static constexpr double kLinearEnd = kLinearBins * kBinWidth;  ///< µs
  static constexpr double kLogRatio = 1.05;  ///< each log bin's upper edge over its lower
  static constexpr int kLogBins = 400;       ///< 1 ms × 1.05^400 ≈ 3·10^8 µs: beyond any stall
  static constexpr int kBins = kLinearBins + kLogBins;

  void record(double us) {
    ++bins_[static_cast<std::size_t>(binOf(us))];
    ++count_;
    if (us > max_) max_ = us;
  }

  /// Bin of a value (µs): linear below 1 ms, logarithmic above, the last one open-ended.
  static int binOf(double us) {
    if (!(us > 0.0)) return 0;
    if (us < kLinearEnd) return static_cast<int>(us / kBinWidth);
    const int k = static_cast<int>(std::log(us / kLinearEnd) / std::log(kLogRatio));
    return kLinearBins + (k < kLogBins - 1 ? k : kLogBins - 1);
  }

  /// Upper edge of bin `i` (µs).
  static double upperEdge(int i) {
    if (i < kLinearBins) return (i + 1) * kBinWidth;
    return kLinearEnd * std::pow(kLogRatio, i - kLinearBins + 1);
  }

  /// p50, p99 (upper edge of their bins, at most the maximum) and the exact maximum, µs.
  link::TimingFigures figures() const {
    link::TimingFigures f;
    f.max = max_;
    if (count_ == 0) return f;
    const std::uint64_t p50 = (count_ + 1) / 2, p99 = (count_ * 99 + 99) / 100;
    std::uint64_t seen = 0;
    bool have50 = false;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[static_cast<std::size_t>(i)];
      const double edge = std::fmin(upperEdge(i), max_);
      if (!have50 && seen >= p50) {
        f.p50 = edge;
        have50 = true;
      }
      if (seen >= p99) {
        f.p99 = edge;
        break;
      }
    }
    return f;
  }

  std::uint64_t count() const { return count_; }
  const std::array<std::uint64_t, kBins>& bins() const { return bins_; }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace nacelle::loop
