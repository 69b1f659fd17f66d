// SPDX-License-Identifier: GPL-3.0-or-later
// The RT loop's timing histogram: percentiles read off the bins over the whole range, so a loop
// that is often more than 1 ms late shows its real p99, not its maximum.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <iterator>
#include <random>
#include <vector>

#include "loop/timing_statistics.hpp"
#include "loop/worst_cycles.hpp"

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

TEST(WorstCycles, KeepsTheSlowestCyclesSlowestFirstWithTheirNumbers) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> compute(1.0, 50.0);
  std::vector<std::pair<double, std::uint64_t>> all;
  WorstCycles worst;
  EXPECT_EQ(worst.size(), 0u);
  for (std::uint64_t cycle = 0; cycle < 5000; ++cycle) {
    const double us = compute(rng);
    worst.record(cycle, us);
    all.emplace_back(us, cycle);
    if (cycle == 3) {
      EXPECT_EQ(worst.size(), 4u) << "fewer cycles than it keeps: every one";
    }
  }
  std::sort(all.begin(), all.end(), std::greater<>());
  ASSERT_EQ(worst.size(), WorstCycles::kKept);
  std::size_t k = 0;
  for (const SlowCycle& c : worst) {
    EXPECT_EQ(c.compute_us, all[k].first) << k;
    EXPECT_EQ(c.cycle, all[k].second) << k;
    ++k;
  }
  // A cycle no slower than the last kept changes nothing; a slower one enters in its place.
  worst.record(9000, all[WorstCycles::kKept - 1].first);
  EXPECT_NE(std::prev(worst.end())->cycle, 9000u);
  worst.record(9001, 1e6);
  EXPECT_EQ(worst.begin()->cycle, 9001u);
  EXPECT_EQ(std::prev(worst.end())->compute_us, all[WorstCycles::kKept - 2].first);
}

}  // namespace
}  // namespace nacelle::loop
