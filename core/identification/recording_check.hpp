// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What both robots' identifications refuse in a recording before fitting it: unequal lengths,
// a run too short, a value that is not finite (a fault), a gap (a missed sample, or two runs
// joined: the differences across it would be wrong).

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace nacelle::identification {

/// Why the recording (`time`, `position`, `effort` at `period`, `edge` s left out at each end)
/// cannot be fitted; empty when it can. `effort` names the commands in messages.
template <class Position, class Effort>
std::string checkRecording(double period, const std::vector<double>& time,
                           const std::vector<Position>& position, const std::vector<Effort>& effort,
                           double edge, const char* efforts) {
  if (!(period > 0.0) || !std::isfinite(period)) return "the period is not a positive number";
  const std::size_t n = time.size();
  if (position.size() != n || effort.size() != n)
    return std::string("times, positions and ") + efforts + " have different lengths";
  if (static_cast<double>(n) * period < 2.0 + 2.0 * edge)
    return "the recording is shorter than 2 s";
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(time[k]) || !position[k].allFinite() || !effort[k].allFinite())
      return "sample " + std::to_string(k) + " holds a value that is not finite (a fault)";
    if (k > 0 && std::abs(time[k] - time[k - 1] - period) > 1e-3 * period)
      return "a gap between samples " + std::to_string(k - 1) + " and " + std::to_string(k) + " (" +
             std::to_string(time[k] - time[k - 1]) + " s, period " + std::to_string(period) + " s)";
  }
  return {};
}

}  // namespace nacelle::identification
