// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The instants at which a move check evaluates a profile: an even grid over the whole move, and
// the profile's own phases sampled however short they are. An even grid alone steps over a
// phase shorter than its spacing (issue 39: a 0.4 ms acceleration at 1/1000 of a 0.4 s move
// fell between two 0.5 ms samples, and a 1 173 N move passed a 675 N check). RT-safe: no
// allocation, fixed-size arrays only.

#include <algorithm>
#include <array>
#include <cstddef>

#include "trajectory/motion_profile.hpp"

namespace nacelle::trajectory {

/// Samples in each piece between two consecutive breakpoints of a profile, its first
/// breakpoint included (the last is the next piece's first, or T).
inline constexpr int kSamplesPerPiece = 8;

/// Why kSamplesPerPiece samples a piece are enough. Inside a piece the profile is smooth and
/// monotone, and its acceleration is a quarter of a half sine at most (the sine-ramp's from a
/// phase boundary to the peak between; the cycloid's and the quintic's are as smooth). A drive's
/// force is a smooth function of pose, speed and acceleration, and within a short phase the
/// acceleration's share of it dominates: over a piece it rises and falls like a sine whose
/// half period is at least twice the piece. With K samples a piece, its peak is at most half a
/// spacing from a sample, where a sine A·sin(πu/t_a) is still at least A·cos(π/4K) — 0.48 %
/// below A for K = 8 (the half-sine's own peak is a breakpoint and so a sample exactly). A
/// check raises each sampled force by this factor before comparing it with its limit, so no
/// peak between samples is allowed past the limit. (Speeds need none: within an acceleration
/// piece ṡ is monotone and its extreme is at a breakpoint; during a cruise it is constant and
/// only the pose moves, slowly on the scale of the even grid.)
inline constexpr double kBetweenSamplesAllowance = 1.005;  ///< ≥ 1/cos(π/32) = 1.004838

/// The instants, ascending and each once, of an even grid of `uniform` intervals over [0, T]
/// merged with kSamplesPerPiece samples in every piece between the profile's breakpoints: at
/// most uniform + 1 + kMaxPhaseSamples in all, however short a phase or long the move.
class CheckInstants {
 public:
  static constexpr int kMaxPhaseSamples =
      (ProfileBreakpoints::kCapacity - 1) * kSamplesPerPiece + 1;

  CheckInstants() = default;
  CheckInstants(const MotionProfile& profile, int uniform)
      : duration_(profile.duration()), uniform_(std::max(1, uniform)) {
    const ProfileBreakpoints b = profile.breakpoints();
    for (int p = 0; p + 1 < b.count; ++p) {
      const double begin = b.t[static_cast<std::size_t>(p)];
      const double end = b.t[static_cast<std::size_t>(p + 1)];
      for (int k = 0; k < kSamplesPerPiece; ++k)
        add(std::min(end, begin + (end - begin) * k / kSamplesPerPiece));
    }
    add(duration_);
  }
  /// An even grid alone, for a path without phases (an excitation's smooth Fourier series).
  CheckInstants(double duration, int uniform)
      : duration_(duration), uniform_(std::max(1, uniform)) {}

  /// The next instant (s) into `t`; false once every one was given.
  bool next(double& t) {
    const bool grid_left = next_uniform_ <= uniform_, phase_left = next_phase_ < phase_count_;
    if (!grid_left && !phase_left) return false;
    // n·T/N rather than n·(T/N): the grid's last instant is T exactly.
    const double grid = grid_left ? duration_ * next_uniform_ / uniform_ : 0.0;
    const double phase = phase_left ? phase_[static_cast<std::size_t>(next_phase_)] : 0.0;
    t = !phase_left ? grid : !grid_left ? phase : std::min(grid, phase);
    // An instant on both lists is checked once.
    if (grid_left && grid <= t) ++next_uniform_;
    if (phase_left && phase <= t) ++next_phase_;
    return true;
  }

 private:
  void add(double t) {
    // A piece shorter than the resolution of its instants yields some of them twice.
    if (phase_count_ == 0 || t > phase_[static_cast<std::size_t>(phase_count_ - 1)])
      phase_[static_cast<std::size_t>(phase_count_++)] = t;
  }

  double duration_ = 0.0;
  int uniform_ = 1;
  std::array<double, kMaxPhaseSamples> phase_{};
  int phase_count_ = 0;
  int next_uniform_ = 0, next_phase_ = 0;
};

}  // namespace nacelle::trajectory
