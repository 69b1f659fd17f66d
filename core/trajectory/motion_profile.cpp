// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/motion_profile.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

namespace nacelle::trajectory {

std::string_view profileName(ProfileKind kind) {
  switch (kind) {
    case ProfileKind::kSineRamp:
      return "sine-ramp";
    case ProfileKind::kCycloidal:
      return "cycloidal";
    case ProfileKind::kQuintic:
      return "quintic";
  }
  return "unknown";
}

std::optional<ProfileKind> parseProfile(std::string_view name) {
  for (const ProfileKind k :
       {ProfileKind::kSineRamp, ProfileKind::kCycloidal, ProfileKind::kQuintic})
    if (profileName(k) == name) return k;
  return std::nullopt;
}

MotionProfile::MotionProfile(ProfileKind kind, double duration, double acceleration_fraction)
    : kind_(kind), duration_(duration), acceleration_fraction_(acceleration_fraction) {
  assert(duration > 0.0 && acceleration_fraction > 0.0 && acceleration_fraction <= 0.5);
  // Accelerating over t_a with a half sine averages half the cruise speed, so the distance is
  // V (T − t_a) = 1.
  cruise_speed_ = 1.0 / (duration_ * (1.0 - acceleration_fraction_));
}

std::array<double, 2> MotionProfile::peakAccelerationInstants() const {
  const double T = duration_;
  switch (kind_) {
    case ProfileKind::kCycloidal:  // s̈ ∝ sin(2πτ)
      return {0.25 * T, 0.75 * T};
    case ProfileKind::kQuintic: {  // s̈ ∝ τ − 3τ² + 2τ³, whose derivative 1 − 6τ + 6τ² is 0
      const double tau = (3.0 - std::sqrt(3.0)) / 6.0;
      return {tau * T, (1.0 - tau) * T};
    }
    case ProfileKind::kSineRamp:
      break;
  }
  const double ta = acceleration_fraction_ * T;  // the same t_a as at() uses
  return {0.5 * ta, T - 0.5 * ta};
}

ProfileBreakpoints MotionProfile::breakpoints() const {
  const double T = duration_;
  const std::array<double, 2> peak = peakAccelerationInstants();
  ProfileBreakpoints b;
  const auto add = [&b](double t) {
    // Ascending and each once: a sine-ramp of halves has no cruise (t_a = T − t_a), and one
    // whose t_a is below the resolution of T has instants that round together.
    if (b.count == 0 || t > b.t[static_cast<std::size_t>(b.count - 1)])
      b.t[static_cast<std::size_t>(b.count++)] = t;
  };
  add(0.0);
  add(peak[0]);
  if (kind_ == ProfileKind::kSineRamp) {
    const double ta = acceleration_fraction_ * T;
    add(ta);
    add(T - ta);
  } else {
    add(0.5 * T);  // the top speed, where s̈ changes sign
  }
  add(peak[1]);
  add(T);
  return b;
}

ProfilePoint MotionProfile::at(double t) const {
  constexpr double kPi = std::numbers::pi;
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  if (t >= duration_) return {1.0, 0.0, 0.0};
  const double tau = t / duration_;
  switch (kind_) {
    case ProfileKind::kCycloidal: {
      const double a = 2.0 * kPi * tau;
      return {tau - std::sin(a) / (2.0 * kPi), (1.0 - std::cos(a)) / duration_,
              2.0 * kPi * std::sin(a) / (duration_ * duration_)};
    }
    case ProfileKind::kQuintic: {
      const double t2 = tau * tau, t3 = t2 * tau;
      return {t3 * (10.0 - 15.0 * tau + 6.0 * t2),
              30.0 * t2 * (1.0 - tau) * (1.0 - tau) / duration_,
              60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (duration_ * duration_)};
    }
    case ProfileKind::kSineRamp:
      break;
  }
  // Sine/ramp: ṡ rises as V(1 − cos(πt/t_a))/2, cruises at V, falls symmetrically.
  const double v = cruise_speed_;
  const double ta = acceleration_fraction_ * duration_;
  const auto rising = [&](double u) {  // u in [0, t_a]
    const double phase = kPi * u / ta;
    return ProfilePoint{0.5 * v * (u - ta / kPi * std::sin(phase)),
                        0.5 * v * (1.0 - std::cos(phase)), 0.5 * v * kPi / ta * std::sin(phase)};
  };
  if (t < ta) return rising(t);
  if (t <= duration_ - ta) return {0.5 * v * ta + v * (t - ta), v, 0.0};
  const ProfilePoint mirror = rising(duration_ - t);
  return {1.0 - mirror.s, mirror.s_dot, -mirror.s_ddot};
}

}  // namespace nacelle::trajectory
