// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The study's random numbers: SplitMix64 and draws of our own, the same on every machine.
// std's distributions are implementation-defined, and shards may run on machines with another
// standard library; a study's cells must not depend on which.

#include <cmath>
#include <cstdint>

namespace nacelle::experiment {

/// SplitMix64's mixing step: a seed per group (or per design) from the study seed and an
/// index, so that a group's draws never depend on which groups ran before it, where or when.
inline std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A small generator with its own uniform and normal draws.
class SeededDraw {
 public:
  explicit SeededDraw(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    state_ = mix(state_);
    return static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// A whole number in [0, n), n > 0 (for shuffles).
  std::uint64_t below(std::uint64_t n) {
    state_ = mix(state_);
    return state_ % n;  // n is small beside 2^64: the bias is below 1e-13
  }
  std::uint64_t bits() {
    state_ = mix(state_);
    return state_;
  }
  double normal() {  // Box–Muller, one of the pair
    const double u = 1.0 - uniform();
    const double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * v);
  }

 private:
  std::uint64_t state_;
};

}  // namespace nacelle::experiment
