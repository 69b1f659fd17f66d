// SPDX-License-Identifier: GPL-3.0-or-later
// The peak and RMS figures every report of drive forces is drawn from.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "distribution/force_figures.hpp"

namespace nacelle::distribution {
namespace {

using Figures4 = ForceFigures<4>;

TEST(ForceFigures, WithoutASampleEveryFigureIsZeroAndNoDriveHoldsThePeak) {
  const Figures4 f;
  EXPECT_EQ(f.samples(), 0);
  EXPECT_EQ(f.peak(), 0.0);
  EXPECT_EQ(f.peakDrive(), -1);
  EXPECT_EQ(f.rms(), 0.0);
  EXPECT_TRUE(f.rmsPerDrive().isZero());
  EXPECT_TRUE(f.peakPerDrive().isZero());
}

TEST(ForceFigures, PeakIsTheLargestMagnitudeAndRmsIsOverDrivesAndSamples) {
  Figures4 f;
  f.add(Eigen::Vector4d(3.0, -4.0, 0.0, 0.0), 1.0);
  f.add(Eigen::Vector4d(0.0, 0.0, -5.0, 1.0), 2.0);
  EXPECT_EQ(f.samples(), 2);
  EXPECT_DOUBLE_EQ(f.peak(), 5.0);
  EXPECT_EQ(f.peakDrive(), 2);
  EXPECT_DOUBLE_EQ(f.peakTime(), 2.0);
  EXPECT_TRUE(f.peakPerDrive().isApprox(Eigen::Vector4d(3.0, 4.0, 5.0, 1.0)));
  EXPECT_DOUBLE_EQ(f.rms(), std::sqrt(51.0 / 8.0));
  const Eigen::Vector4d per_drive = f.rmsPerDrive();
  EXPECT_DOUBLE_EQ(per_drive[0], std::sqrt(4.5));
  EXPECT_DOUBLE_EQ(per_drive[1], std::sqrt(8.0));
  EXPECT_DOUBLE_EQ(per_drive[2], std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(per_drive[3], std::sqrt(0.5));
}

TEST(ForceFigures, AnAllZeroFirstSampleStillNamesAPeakDrive) {
  ForceFigures<2> f;
  f.add(Eigen::Vector2d::Zero(), 0.5);
  EXPECT_EQ(f.peakDrive(), 0);
  EXPECT_DOUBLE_EQ(f.peakTime(), 0.5);
  EXPECT_EQ(f.peak(), 0.0);
}

TEST(ForceFigures, TheEarlierOfTwoEqualPeaksIsKeptSampleBySampleAndByMerge) {
  Figures4 one_by_one;
  one_by_one.add(Eigen::Vector4d(0.0, 7.0, 0.0, 0.0), 1.0);
  one_by_one.add(Eigen::Vector4d(0.0, 0.0, -7.0, 0.0), 2.0);
  EXPECT_EQ(one_by_one.peakDrive(), 1);
  Figures4 first, second;
  first.add(Eigen::Vector4d(0.0, 7.0, 0.0, 0.0), 1.0);
  second.add(Eigen::Vector4d(0.0, 0.0, -7.0, 0.0), 2.0);
  first.merge(second);
  EXPECT_EQ(first.peakDrive(), 1);
  EXPECT_DOUBLE_EQ(first.peakTime(), 1.0);
}

TEST(ForceFigures, MergingTheFiguresOfTwoSpansGivesTheFiguresOfTheirSamples) {
  std::mt19937 random(7);
  std::normal_distribution<double> force(0.0, 200.0);
  std::vector<Eigen::Vector4d> samples(300);
  for (Eigen::Vector4d& s : samples)
    s = {force(random), force(random), force(random), force(random)};
  for (const std::size_t split :
       {std::size_t{0}, std::size_t{1}, std::size_t{137}, samples.size()}) {
    Figures4 all, before, after;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const double t = 1e-3 * static_cast<double>(k);
      all.add(samples[k], t);
      (k < split ? before : after).add(samples[k], t);
    }
    before.merge(after);
    EXPECT_EQ(before.samples(), all.samples());
    EXPECT_DOUBLE_EQ(before.peak(), all.peak());
    EXPECT_EQ(before.peakDrive(), all.peakDrive());
    EXPECT_DOUBLE_EQ(before.peakTime(), all.peakTime());
    EXPECT_TRUE(before.peakPerDrive() == all.peakPerDrive());
    EXPECT_NEAR(before.rms(), all.rms(), 1e-9 * all.rms());
    EXPECT_TRUE(before.rmsPerDrive().isApprox(all.rmsPerDrive(), 1e-12));
  }
}

}  // namespace
}  // namespace nacelle::distribution
