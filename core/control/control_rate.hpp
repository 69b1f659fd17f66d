// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The rule a control loop's rate keeps, wherever a rate is given (nacelle-rt's --rate, either
// robot's control.rate): from 100 Hz, below which the loop no longer controls, to 10 kHz,
// above which it only busies the CPU; and at least ten cycles per period of the controller's
// natural frequency, so that the discrete loop behaves like the continuous law it samples.

namespace nacelle::control {

inline constexpr double kMinControlRate = 100.0;    ///< Hz
inline constexpr double kMaxControlRate = 10000.0;  ///< Hz
/// The least number of control cycles per period of the natural frequency.
inline constexpr double kCyclesPerNaturalPeriod = 10.0;

enum class ControlRateProblem {
  kNone,
  kOutOfRange,       ///< not within [kMinControlRate, kMaxControlRate] (or not a number)
  kTooSlowForGains,  ///< under kCyclesPerNaturalPeriod times the natural frequency
};

/// What is wrong with running a controller of `natural_frequency` (Hz) at `rate` (Hz).
constexpr ControlRateProblem controlRateProblem(double rate, double natural_frequency) {
  if (!(rate >= kMinControlRate && rate <= kMaxControlRate)) return ControlRateProblem::kOutOfRange;
  if (natural_frequency * kCyclesPerNaturalPeriod > rate)
    return ControlRateProblem::kTooSlowForGains;
  return ControlRateProblem::kNone;
}

}  // namespace nacelle::control
