// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A study's sweep: parameters of the robot configuration (any number its loader reads, by its
// key) or of the study itself, set per sweep point, the points a full grid (linear or
// log-spaced values, or a list) or a design over ranges (a Latin hypercube or a Sobol
// sequence, each from a seed). Every cell of the study runs at every point.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace nacelle::experiment {

enum class SweepDesign { kGrid, kLatinHypercube, kSobol };

/// At most this many points: each is a robot configuration read and kept for the run.
inline constexpr std::size_t kMaxSweepPoints = 20000;
/// Sobol's direction numbers are Joe and Kuo's (2008) for this many dimensions.
inline constexpr std::size_t kMaxSobolParameters = 12;

struct SweepParameter {
  std::string key;         ///< as the study names it, with its [i]: the column's name
  std::string config_key;  ///< the configuration's key without [i] ("" for a study setting)
  std::size_t index = 0;   ///< 1-based element of a list entry, 0 for the whole entry
  std::string unit;
  std::vector<double> values;   ///< a grid's values, in the file's order
  double from = 0.0, to = 0.0;  ///< a design's range
  bool log = false;             ///< a design's range sampled in log space
  std::string origin;           ///< "FILE:LINE: sweep.parameters.KEY", for messages
};

struct StudySweep {
  SweepDesign design = SweepDesign::kGrid;
  std::size_t points = 0;  ///< a design's point count (a grid's is the product of its lists)
  std::uint64_t seed = 1;
  std::vector<SweepParameter> parameters;

  bool empty() const { return parameters.empty(); }
  /// 1 for no sweep.
  std::size_t pointCount() const;
};

/// The points, one row a point, the parameters' values in their order. A grid's first
/// parameter is the outermost (its value changes slowest), as the study's other lists.
std::vector<std::vector<double>> sweepPoints(const StudySweep& sweep);

/// `count` points of Sobol's sequence in [0, 1)^`dimensions` (dimensions ≤
/// kMaxSobolParameters), each dimension digitally shifted by a draw from `seed`: the shift
/// keeps the sequence's stratification (every 2^k points fill each 1/2^k interval once).
std::vector<std::vector<double>> sobolPoints(std::size_t count, std::size_t dimensions,
                                             std::uint64_t seed);

/// `count` points of a Latin hypercube in [0, 1)^`dimensions`: each dimension's values fall
/// one in each of `count` equal intervals, in an order and at a place drawn from `seed`.
std::vector<std::vector<double>> latinHypercube(std::size_t count, std::size_t dimensions,
                                                std::uint64_t seed);

}  // namespace nacelle::experiment
