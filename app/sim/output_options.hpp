// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The output options of nacelle-sim's experiments (--json, --csv DIR, --plots DIR) and what
// they need: folders created up front, and an offscreen Qt application to draw figures.

#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

class QApplication;

namespace nacelle::sim {

struct OutputOptions {
  bool json = false;
  std::string csv_dir;
  std::string plots_dir;
};

void addOutputOptions(CLI::App& command, OutputOptions& o, const std::string& csv_help);

/// Creates `dir` if needed; a UsageError naming `option` when it cannot.
std::filesystem::path prepareDir(const std::string& dir, const char* option);

/// The --csv and --plots folders, created up front (before minutes of simulation, so that a
/// folder that cannot be written is said at once); empty paths where not asked for.
struct OutputFolders {
  std::filesystem::path csv, plots;
};
OutputFolders prepareOutput(const OutputOptions& o);

/// A QApplication on the offscreen platform, so figures render on a machine without a display.
class OffscreenGui {
 public:
  OffscreenGui();
  ~OffscreenGui();
  OffscreenGui(const OffscreenGui&) = delete;
  OffscreenGui& operator=(const OffscreenGui&) = delete;

 private:
  int argc_ = 1;
  char name_[12] = "nacelle-sim";
  char* argv_[2] = {name_, nullptr};
  std::unique_ptr<QApplication> app_;
};

}  // namespace nacelle::sim
