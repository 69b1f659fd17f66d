// SPDX-License-Identifier: GPL-3.0-or-later
// The numbers of a simulated start as a host takes them (nacelle-rt's --home, the simulated
// robot's home=).
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "host/robot_module.hpp"

namespace nacelle::host {

bool parseStart(const std::string& text, std::string_view format, std::vector<double>& out) {
  const auto count = static_cast<std::size_t>(std::count(format.begin(), format.end(), ',') + 1);
  out.clear();
  const char* p = text.c_str();
  while (out.size() < count) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v)) return false;
    out.push_back(v);
    p = end;
    if (out.size() < count && *p++ != ',') return false;
  }
  return *p == '\0';
}

}  // namespace nacelle::host
