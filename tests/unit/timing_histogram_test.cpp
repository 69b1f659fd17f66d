// SPDX-License-Identifier: GPL-3.0-or-later
// The RT loop's timing histogram: percentiles read off the bins over the whole range, so a loop
// that is often more than 1 ms late shows its real p99, not its maximum.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "loop/timing_statistics.hpp"

namespace nacelle::loop {
namespace {

double exactPercentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
  return values[std::max<std::size_t>(rank, 1) - 1];
}

TEST(TimingHistogram, P99BeyondOneMillisecondIsTheP99NotTheMaximum) {
  // 95 % of cycles on time (~50 µs), 5 % between 2 and 20 ms late: a stalled VM.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> on_time(40.0, 60.0), late(2000.0, 20000.0);
  std::vector<double> values;
  TimingHistogram h;
  for (int i = 0; i < 20000; ++i) {
    const double v = i % 20 == 0 ? late(random) : on_time(random);
    values.push_back(v);
    h.record(v);
  }
  const link::TimingFigures f = h.figures();
  const double p99 = exactPercentile(values, 0.99), p50 = exactPercentile(values, 0.5);
  EXPECT_LT(f.p99, 0.95 * f.max) << "p99 must not read as the maximum";
  EXPECT_GE(f.p99, p99);
  EXPECT_LE(f.p99, p99 * TimingHistogram::kLogRatio + 1e-9) << "within one 5 % bin";
  EXPECT_GE(f.p50, p50);
  EXPECT_LE(f.p50, p50 + TimingHistogram::kBinWidth);
  EXPECT_DOUBLE_EQ(f.max, *std::max_element(values.begin(), values.end()));
}

TEST(TimingHistogram, BinsCoverEveryValueInOrder) {
  double previous = 0.0;
  for (int i = 0; i < TimingHistogram::kBins; ++i) {
    const double edge = TimingHistogram::upperEdge(i);
    EXPECT_GT(edge, previous) << i;
    previous = edge;
  }
  EXPECT_EQ(TimingHistogram::binOf(-3.0), 0);
  EXPECT_EQ(TimingHistogram::binOf(0.1), 0);
  EXPECT_EQ(TimingHistogram::binOf(999.9), TimingHistogram::kLinearBins - 1);
  EXPECT_EQ(TimingHistogram::binOf(1e12), TimingHistogram::kBins - 1) << "open-ended";
  for (const double us : {1000.0, 1234.5, 5e4, 3e6}) {
    const int bin = TimingHistogram::binOf(us);
    EXPECT_LE(us, TimingHistogram::upperEdge(bin) * (1 + 1e-12)) << us;
    EXPECT_GT(us, TimingHistogram::upperEdge(bin - 1) * (1 - 1e-12)) << us;
  }
}

}  // namespace
}  // namespace nacelle::loop
