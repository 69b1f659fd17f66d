// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl run as a user runs it from a shell, for the integration tests.

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "integration/rt_process.hpp"

namespace nacelle::testing {

/// nacelle-ctl with `args`; its exit code, stderr in `err` and stdout in `out`.
inline int ctl(const std::vector<std::string>& args, std::string* err = nullptr,
               std::string* out = nullptr) {
  static int counter = 0;
  const std::string base =
      ::testing::TempDir() + "ctl-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  std::string line = NACELLE_CTL_PATH;
  for (const auto& a : args) line += " '" + a + "'";
  line += " > " + base + ".out 2> " + base + ".err";
  const int status = std::system(line.c_str());
  if (err) *err = readFile(base + ".err");
  if (out) *out = readFile(base + ".out");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace nacelle::testing
