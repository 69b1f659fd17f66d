// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/sweep_design.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "experiment/seeded_draw.hpp"

namespace nacelle::experiment {

std::size_t StudySweep::pointCount() const {
  if (parameters.empty()) return 1;
  if (design != SweepDesign::kGrid) return points;
  std::size_t n = 1;
  for (const SweepParameter& p : parameters) n *= p.values.size();
  return n;
}

namespace {

/// Joe and Kuo's primitive polynomials and initial direction numbers (new-joe-kuo-6.21201,
/// dimensions 2 to 12; the first dimension is van der Corput's): s, a, m_1..m_s.
struct SobolDimension {
  unsigned s, a;
  std::array<unsigned, 5> m;
};
constexpr SobolDimension kJoeKuo[] = {{1, 0, {1}},
                                      {2, 1, {1, 3}},
                                      {3, 1, {1, 3, 1}},
                                      {3, 2, {1, 1, 1}},
                                      {4, 1, {1, 1, 3, 3}},
                                      {4, 4, {1, 3, 5, 13}},
                                      {5, 2, {1, 1, 5, 5, 17}},
                                      {5, 4, {1, 1, 5, 5, 5}},
                                      {5, 7, {1, 1, 7, 11, 19}},
                                      {5, 11, {1, 1, 5, 1, 1}},
                                      {5, 13, {1, 1, 1, 3, 11}}};
static_assert(std::size(kJoeKuo) + 1 == kMaxSobolParameters);

constexpr unsigned kBits = 32;

/// The 32 direction numbers V_1..V_32 (scaled by 2^32) of dimension `d` (0-based).
std::array<std::uint32_t, kBits> directions(std::size_t d) {
  std::array<std::uint32_t, kBits> v{};
  if (d == 0) {
    for (unsigned i = 0; i < kBits; ++i) v[i] = 1u << (kBits - 1 - i);
    return v;
  }
  const SobolDimension& dim = kJoeKuo[d - 1];
  for (unsigned i = 0; i < dim.s; ++i) v[i] = dim.m[i] << (kBits - 1 - i);
  for (unsigned i = dim.s; i < kBits; ++i) {
    v[i] = v[i - dim.s] ^ (v[i - dim.s] >> dim.s);
    for (unsigned k = 1; k < dim.s; ++k)
      if ((dim.a >> (dim.s - 1 - k)) & 1u) v[i] ^= v[i - k];
  }
  return v;
}

}  // namespace

std::vector<std::vector<double>> sobolPoints(std::size_t count, std::size_t dimensions,
                                             std::uint64_t seed) {
  std::vector<std::vector<double>> points(count, std::vector<double>(dimensions));
  SeededDraw draw(mix(seed ^ 0x736F626F6Cull));  // "sobol"
  for (std::size_t d = 0; d < dimensions; ++d) {
    const std::array<std::uint32_t, kBits> v = directions(d);
    const auto shift = static_cast<std::uint32_t>(draw.bits() >> 32);
    std::uint32_t x = 0;
    for (std::size_t n = 0; n < count; ++n) {
      // Gray-code order: point n differs from n−1 by the direction of n−1's lowest zero bit.
      if (n > 0) {
        unsigned c = 0;
        for (std::size_t m = n - 1; m & 1u; m >>= 1) ++c;
        x ^= v[c];
      }
      points[n][d] = static_cast<double>(x ^ shift) * 0x1.0p-32;
    }
  }
  return points;
}

std::vector<std::vector<double>> latinHypercube(std::size_t count, std::size_t dimensions,
                                                std::uint64_t seed) {
  std::vector<std::vector<double>> points(count, std::vector<double>(dimensions));
  SeededDraw draw(mix(seed ^ 0x6C6873ull));  // "lhs"
  std::vector<std::size_t> stratum(count);
  for (std::size_t d = 0; d < dimensions; ++d) {
    std::iota(stratum.begin(), stratum.end(), std::size_t{0});
    for (std::size_t i = count; i > 1; --i)  // Fisher–Yates with our own draws
      std::swap(stratum[i - 1], stratum[draw.below(i)]);
    for (std::size_t n = 0; n < count; ++n)
      points[n][d] =
          (static_cast<double>(stratum[n]) + draw.uniform()) / static_cast<double>(count);
  }
  return points;
}

std::vector<std::vector<double>> sweepPoints(const StudySweep& sweep) {
  const std::size_t dims = sweep.parameters.size();
  if (dims == 0) return {{}};
  if (sweep.design == SweepDesign::kGrid) {
    std::vector<std::vector<double>> points(sweep.pointCount(), std::vector<double>(dims));
    for (std::size_t n = 0; n < points.size(); ++n) {
      std::size_t rest = n;
      for (std::size_t d = dims; d-- > 0;) {  // the last parameter innermost
        const std::vector<double>& values = sweep.parameters[d].values;
        points[n][d] = values[rest % values.size()];
        rest /= values.size();
      }
    }
    return points;
  }
  std::vector<std::vector<double>> unit = sweep.design == SweepDesign::kSobol
                                              ? sobolPoints(sweep.points, dims, sweep.seed)
                                              : latinHypercube(sweep.points, dims, sweep.seed);
  for (std::vector<double>& point : unit)
    for (std::size_t d = 0; d < dims; ++d) {
      const SweepParameter& p = sweep.parameters[d];
      point[d] =
          p.log ? p.from * std::pow(p.to / p.from, point[d]) : p.from + (p.to - p.from) * point[d];
    }
  return unit;
}

}  // namespace nacelle::experiment
