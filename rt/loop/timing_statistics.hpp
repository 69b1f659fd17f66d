#pragma once
// Wake-up latency and compute time of the RT loop as fixed histograms: recording is O(1) and
// allocation-free, percentiles are read off the bins.

#include <array>
#include <cstdint>

#include "link/link_layout.hpp"

namespace nacelle::loop {

class TimingHistogram {
 public:
  static constexpr int kBins = 4000;         ///< 0.25 µs each: 0–1 ms
  static constexpr double kBinWidth = 0.25;  ///< µs

  void record(double us) {
    const int bin = us <= 0.0 ? 0 : static_cast<int>(us / kBinWidth);
    ++bins_[static_cast<std::size_t>(bin < kBins ? bin : kBins)];  // last bin: beyond 1 ms
    ++count_;
    if (us > max_) max_ = us;
  }

  /// p50, p99 (upper edge of their bins) and the exact maximum, µs.
  link::TimingFigures figures() const {
    link::TimingFigures f;
    f.max = max_;
    if (count_ == 0) return f;
    const std::uint64_t p50 = (count_ + 1) / 2, p99 = (count_ * 99 + 99) / 100;
    std::uint64_t seen = 0;
    bool have50 = false;
    for (int i = 0; i <= kBins; ++i) {
      seen += bins_[static_cast<std::size_t>(i)];
      const double edge = i < kBins ? (i + 1) * kBinWidth : max_;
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
  const std::array<std::uint64_t, kBins + 1>& bins() const { return bins_; }

 private:
  std::array<std::uint64_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace nacelle::loop
