// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The ARCHI paper's experiment (section IV.3): a 400 ms sine/ramp move from
// (0.95 m, −0.5 m, π/2) to (1.35 m, −0.65 m, 0), and the same move back.

#include <cstdio>
#include <numbers>

#include "robots/archi/archi_types.hpp"
#include "trajectory/cartesian_move.hpp"

namespace nacelle::trajectory {

inline const archi::Pose kArchiPaperStart(0.95, -0.5, std::numbers::pi / 2);
inline const archi::Pose kArchiPaperEnd(1.35, -0.65, 0.0);
inline constexpr double kArchiPaperDuration = 0.4;  ///< s
/// The peak drive force the paper measured on this move, by strategy: two-arm, min-2, min-inf
/// (N). What a reproduction is compared with, never an input to one.
inline constexpr double kArchiPaperPeakForce[3] = {152.0, 141.0, 120.0};

/// The paper's peaks as the programs print them under their own table:
/// "paper:    two-arm 152 N (+8 %), min-2 141 N (reference), min-inf 120 N (-15 %)".
inline void printArchiPaperPeaks(std::FILE* out) {
  const double* f = kArchiPaperPeakForce;
  std::fprintf(
      out,
      "paper:    two-arm %.0f N (%+.0f %%), min-2 %.0f N (reference), min-inf %.0f N (%+.0f %%)\n",
      f[0], 100.0 * (f[0] / f[1] - 1.0), f[1], f[2], 100.0 * (f[2] / f[1] - 1.0));
}

inline CartesianMove archiPaperMove() {
  return {kArchiPaperStart, kArchiPaperEnd,
          MotionProfile(ProfileKind::kSineRamp, kArchiPaperDuration)};
}

inline CartesianMove archiPaperReturnMove() {
  return {kArchiPaperEnd, kArchiPaperStart,
          MotionProfile(ProfileKind::kSineRamp, kArchiPaperDuration)};
}

}  // namespace nacelle::trajectory
