// SPDX-License-Identifier: GPL-3.0-or-later
// A study's sweep designs: Sobol's sequence as Joe and Kuo define it, stratified whatever its
// seed's shift; a Latin hypercube with one point in each interval of every parameter; grids in
// the study's order; each the same from the same seed and another from another.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "experiment/sweep_design.hpp"

namespace nacelle::experiment {
namespace {

std::uint32_t bitsOf(double x) {
  return static_cast<std::uint32_t>(x * 4294967296.0);
}

TEST(SweepDesign, SobolIsJoeAndKuosSequenceUnderItsSeedsDigitalShift) {
  // The first eight points of the unscrambled sequence in three dimensions (the published
  // values; also scipy.stats.qmc.Sobol(d=3, scramble=False)). The seed XORs each dimension
  // with one word: point n XOR point 0 takes it off.
  const double expected[8][3] = {{0, 0, 0},
                                 {0.5, 0.5, 0.5},
                                 {0.75, 0.25, 0.25},
                                 {0.25, 0.75, 0.75},
                                 {0.375, 0.375, 0.625},
                                 {0.875, 0.875, 0.125},
                                 {0.625, 0.125, 0.875},
                                 {0.125, 0.625, 0.375}};
  for (const std::uint64_t seed : {1ull, 7ull, 123456ull}) {
    const auto points = sobolPoints(8, 3, seed);
    for (int n = 0; n < 8; ++n)
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ((bitsOf(points[n][d]) ^ bitsOf(points[0][d])) * 0x1.0p-32, expected[n][d])
            << "seed " << seed << " point " << n << " dimension " << d;
  }
}

TEST(SweepDesign, SobolFillsEveryIntervalOnceInEachDimensionAndEachPairOfTheFirstTwo) {
  // 2^k points: each dimension's values fall one in each 1/2^k interval (every dimension of a
  // Sobol sequence is a (0, k, 1)-net), and the first two dimensions together put one point in
  // each box of 2^-a × 2^-(k−a) (a (0, k, 2)-net): what a wrong direction number breaks.
  const std::size_t k = 8, count = std::size_t{1} << k;
  const auto points = sobolPoints(count, kMaxSobolParameters, 42);
  for (std::size_t d = 0; d < kMaxSobolParameters; ++d) {
    std::set<std::uint32_t> cells;
    for (const auto& p : points) {
      ASSERT_GE(p[d], 0.0);
      ASSERT_LT(p[d], 1.0);
      cells.insert(bitsOf(p[d]) >> (32 - k));
    }
    EXPECT_EQ(cells.size(), count) << "dimension " << d;
  }
  for (std::size_t a = 0; a <= k; ++a) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> boxes;
    for (const auto& p : points)
      boxes.emplace(a == 0 ? 0u : bitsOf(p[0]) >> (32 - a),
                    a == k ? 0u : bitsOf(p[1]) >> (32 - (k - a)));
    EXPECT_EQ(boxes.size(), count) << "boxes of 2^-" << a << " by 2^-" << k - a;
  }
}

TEST(SweepDesign, ALatinHypercubePutsOnePointInEachIntervalOfEveryParameter) {
  const std::size_t count = 37, dims = 5;
  const auto points = latinHypercube(count, dims, 9);
  for (std::size_t d = 0; d < dims; ++d) {
    std::set<long> strata;
    for (const auto& p : points) strata.insert(std::lround(std::floor(p[d] * count)));
    EXPECT_EQ(strata.size(), count) << "dimension " << d;
    EXPECT_EQ(*strata.begin(), 0);
    EXPECT_EQ(*strata.rbegin(), static_cast<long>(count) - 1);
  }
  // Not the diagonal: the parameters' orders are drawn apart.
  std::size_t same_stratum = 0;
  for (const auto& p : points)
    same_stratum += std::floor(p[0] * count) == std::floor(p[1] * count) ? 1 : 0;
  EXPECT_LT(same_stratum, count / 4);
  EXPECT_EQ(latinHypercube(count, dims, 9), points);
  EXPECT_NE(latinHypercube(count, dims, 10), points);
  EXPECT_NE(sobolPoints(16, 2, 1), sobolPoints(16, 2, 2));
  EXPECT_EQ(sobolPoints(16, 2, 1), sobolPoints(16, 2, 1));
}

TEST(SweepDesign, AGridRunsTheLastParameterInnermostAndADesignMapsItsRanges) {
  StudySweep grid;
  grid.parameters.resize(2);
  grid.parameters[0].values = {1, 2};
  grid.parameters[1].values = {10, 20, 30};
  EXPECT_EQ(grid.pointCount(), 6u);
  const std::vector<std::vector<double>> expected = {{1, 10}, {1, 20}, {1, 30},
                                                     {2, 10}, {2, 20}, {2, 30}};
  EXPECT_EQ(sweepPoints(grid), expected);
  EXPECT_EQ(StudySweep{}.pointCount(), 1u);

  StudySweep design;
  design.design = SweepDesign::kLatinHypercube;
  design.points = 64;
  design.seed = 3;
  design.parameters.resize(2);
  design.parameters[0].from = 10;  // linear
  design.parameters[0].to = 40;
  design.parameters[1].from = 0.01;  // log: as many points in each decade
  design.parameters[1].to = 10;
  design.parameters[1].log = true;
  std::size_t per_decade[3] = {0, 0, 0};
  for (const auto& p : sweepPoints(design)) {
    EXPECT_GE(p[0], 10);
    EXPECT_LT(p[0], 40);
    ASSERT_GE(p[1], 0.01);
    ASSERT_LT(p[1], 10);
    ++per_decade[static_cast<int>(std::floor(std::log10(p[1]) + 2))];
  }
  for (const std::size_t n : per_decade) EXPECT_NEAR(static_cast<double>(n), 64.0 / 3, 1.0);
}

}  // namespace
}  // namespace nacelle::experiment
