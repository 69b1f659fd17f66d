// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/number_list.hpp"

#include <charconv>
#include <cmath>

namespace nacelle::sim {

std::vector<double> parseNumberList(const std::string& text, std::size_t count,
                                    const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double value = 0.0;
    const char* first = item.data();
    const char* last = item.data() + item.size();
    while (first != last && *first == ' ') ++first;
    if (first != last && *first == '+') ++first;
    const auto [end, error] = std::from_chars(first, last, value);
    if (item.empty() || error != std::errc() || end != last)
      throw UsageError(what + ": '" + item + "' is not a number (in '" + text + "')");
    if (!std::isfinite(value)) throw UsageError(what + ": '" + item + "' is not a finite number");
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw UsageError(what + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got " + std::to_string(values.size()) + " in '" +
                     text + "'");
  return values;
}

}  // namespace nacelle::sim
