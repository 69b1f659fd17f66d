// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The peak and RMS of drive forces over a span of samples: the figures by which the papers
// compare strategies (Table 2's peak |F|, the RMS over drives and time). One accumulator for
// every place that reports them (the RT machine's comparison, the offline move and the program
// preview, the study's cells, the console's live table), so that they cannot drift apart.
// Header-only, noexcept, no allocation: the RT cycle adds a sample to it.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace nacelle::distribution {

template <int N>
class ForceFigures {
 public:
  using Forces = Eigen::Matrix<double, N, 1>;

  /// One sample of the N drives' forces (N), taken at `time` (s; kept with the peak).
  void add(const Forces& forces, double time = 0.0) noexcept {
    for (int i = 0; i < N; ++i) {
      const double f = std::abs(forces[i]);
      // The first sample sets the peak even at 0 N: a span's peak drive is always one of its.
      if (f > peak_ || peak_drive_ < 0) {
        peak_ = f;
        peak_drive_ = i;
        peak_time_ = time;
      }
      peak_per_drive_[i] = std::max(peak_per_drive_[i], f);
      squares_[i] += f * f;
    }
    ++samples_;
  }

  /// The figures of `later` folded in, as though its samples had been added here (a program's
  /// from its steps'). An earlier peak wins a tie, as it does sample by sample.
  void merge(const ForceFigures& later) noexcept {
    if (later.peak_drive_ >= 0 && (peak_drive_ < 0 || later.peak_ > peak_)) {
      peak_ = later.peak_;
      peak_drive_ = later.peak_drive_;
      peak_time_ = later.peak_time_;
    }
    peak_per_drive_ = peak_per_drive_.cwiseMax(later.peak_per_drive_);
    squares_ += later.squares_;
    samples_ += later.samples_;
  }

  long samples() const noexcept { return samples_; }
  /// max |F| over drives and samples (N); 0 without a sample.
  double peak() const noexcept { return peak_; }
  /// The drive (0-based) and the time of that peak; -1 and 0 without a sample.
  int peakDrive() const noexcept { return peak_drive_; }
  double peakTime() const noexcept { return peak_time_; }
  /// max |F| of each drive over the samples (N).
  const Forces& peakPerDrive() const noexcept { return peak_per_drive_; }
  /// sqrt(mean of F² over drives and samples) (N); 0 without a sample.
  double rms() const noexcept {
    return samples_ > 0 ? std::sqrt(squares_.sum() / (N * static_cast<double>(samples_))) : 0.0;
  }
  /// Each drive's RMS over the samples (N).
  Forces rmsPerDrive() const noexcept {
    if (samples_ == 0) return Forces::Zero();
    return (squares_ / static_cast<double>(samples_)).cwiseSqrt();
  }

 private:
  Forces peak_per_drive_ = Forces::Zero();
  Forces squares_ = Forces::Zero();
  double peak_ = 0.0;
  double peak_time_ = 0.0;
  int peak_drive_ = -1;
  long samples_ = 0;
};

}  // namespace nacelle::distribution
