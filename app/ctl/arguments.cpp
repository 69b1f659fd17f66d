// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/arguments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "ctl/command.hpp"

namespace nacelle::ctl {

std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      throw Usage(what + ": '" + item + "' is not a number");
    if (!std::isfinite(v)) throw Usage(what + ": '" + item + "' is not a finite number");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count)
    throw Usage(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" +
                text + "'");
  return out;
}

bool isPlanarPose(const std::string& text) {
  return std::count(text.begin(), text.end(), ',') == 1;
}

std::array<double, 3> parsePose(const std::string& text) {
  const bool planar = isPlanarPose(text);
  const std::vector<double> p = parseNumbers(text, planar ? 2 : 3, "--pose");
  return {p[0], p[1], planar ? 0.0 : p[2]};
}

trajectory::ProfileKind parseProfileArgument(const std::string& name) {
  const auto kind = trajectory::parseProfile(name);
  if (!kind) throw Usage("--profile: expected sine-ramp, cycloidal or quintic, got '" + name + "'");
  return *kind;
}

}  // namespace nacelle::ctl
