// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Strict parsing of comma-separated numbers from the command line ("0.95,-0.5,1.5708").

#include <stdexcept>
#include <string>
#include <vector>

namespace nacelle::sim {

/// Bad command-line input; what() is the one line the user sees.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A command that ran and has an answer other than success to give (a refused program: 3).
struct ExitCode {
  int code;
};

/// Exactly `count` finite numbers separated by commas, or a UsageError that names `what`
/// ("--pose") and says what was wrong.
std::vector<double> parseNumberList(const std::string& text, std::size_t count,
                                    const std::string& what);

}  // namespace nacelle::sim
