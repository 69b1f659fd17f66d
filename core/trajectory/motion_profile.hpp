// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Rest-to-rest timing laws s(τ) from 0 to 1 over a duration T: position, speed and acceleration
// of the path parameter, with s(0) = 0, s(T) = 1 and ṡ = 0 at both ends.

#include <array>
#include <optional>
#include <string_view>

namespace nacelle::trajectory {

enum class ProfileKind {
  kSineRamp,   ///< the paper's "sine/ramp": half-sine acceleration, cruise, half-sine braking
  kCycloidal,  ///< s = τ − sin(2πτ)/2π: zero acceleration at both ends
  kQuintic,    ///< 10τ³ − 15τ⁴ + 6τ⁵: zero acceleration at both ends
};

/// A quintic's peak speed over its mean speed (15/8, at mid-move): a quintic that covers a
/// distance d with a peak speed v takes kQuinticPeakToMeanSpeed · d / v.
inline constexpr double kQuinticPeakToMeanSpeed = 1.875;

std::string_view profileName(ProfileKind kind);  ///< "sine-ramp", "cycloidal", "quintic"
std::optional<ProfileKind> parseProfile(std::string_view name);

struct ProfilePoint {
  double s = 0.0;       ///< path parameter, 0..1
  double s_dot = 0.0;   ///< 1/s
  double s_ddot = 0.0;  ///< 1/s²
};

/// Instants of a profile, ascending, each once: the first is 0 and the last T.
struct ProfileBreakpoints {
  static constexpr int kCapacity = 6;  ///< the sine-ramp's 0, t_a/2, t_a, T − t_a, T − t_a/2, T
  std::array<double, kCapacity> t{};
  int count = 0;
};

class MotionProfile {
 public:
  /// `acceleration_fraction` (sine-ramp only): share of T spent accelerating, and again braking;
  /// in (0, 0.5]. 1/3 gives the paper's thirds.
  MotionProfile(ProfileKind kind, double duration, double acceleration_fraction = 1.0 / 3.0);

  /// Clamped to the ends outside [0, T].
  ProfilePoint at(double t) const;

  /// Where the profile's phases begin and end (0, the sine-ramp's t_a and T − t_a, T) and where
  /// its acceleration or speed peaks inside them (peakAccelerationInstants(); the cycloid's and
  /// the quintic's top speed at T/2). Between two consecutive breakpoints s, ṡ and s̈ are each
  /// smooth and monotone, so the extremes of the profile are at breakpoints, and a check that
  /// samples every piece between them finely cannot miss a phase, however short it is.
  ProfileBreakpoints breakpoints() const;
  /// When the acceleration peaks, and then the braking: the middle of each half sine of the
  /// sine-ramp (t_a/2, T − t_a/2), T/4 and 3T/4 for the cycloid, (3 ∓ √3)/6 · T for the quintic.
  std::array<double, 2> peakAccelerationInstants() const;

  ProfileKind kind() const { return kind_; }
  double duration() const { return duration_; }
  double accelerationFraction() const { return acceleration_fraction_; }

 private:
  ProfileKind kind_;
  double duration_;
  double acceleration_fraction_;
  double cruise_speed_;  // sine-ramp: ṡ during the cruise (1/s)
};

}  // namespace nacelle::trajectory
