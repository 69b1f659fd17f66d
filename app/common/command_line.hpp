// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How every Nacelle program reads its command line: help and version on stdout with status 0,
// a bad option as one line "PROGRAM: what was wrong" on stderr with status 2.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>

namespace nacelle::app {

/// std::nullopt once parsed; else the status the program exits with.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv,
                                           const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace nacelle::app
