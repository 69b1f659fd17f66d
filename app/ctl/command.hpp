// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What every nacelle-ctl command shares: the options before the command name, the usage
// error, and how a command file hands its subcommands to main.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace nacelle::ctl {

/// Bad usage: main prints "nacelle-ctl: what()" and exits 2.
struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The options every command reads: which nacelle-rt, and how to answer.
struct GlobalOptions {
  std::string name = "nacelle";  ///< --name: the instance of nacelle-rt
  bool json_output = false;      ///< --json: one JSON object instead of text
};

/// A subcommand and what runs when it was the one given; `run` returns the exit status.
struct Command {
  CLI::App* subcommand = nullptr;
  std::function<int()> run;
};

using Commands = std::vector<Command>;

}  // namespace nacelle::ctl
