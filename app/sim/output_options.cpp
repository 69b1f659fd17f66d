// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/output_options.hpp"

#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

#include <QApplication>

#include "sim/number_list.hpp"

namespace nacelle::sim {

void addOutputOptions(CLI::App& command, OutputOptions& o, const std::string& csv_help) {
  command.add_flag("--json", o.json, "Print one JSON object");
  command.add_option("--csv", o.csv_dir, csv_help);
  command.add_option("--plots", o.plots_dir, "Render PNG figures like the paper's into DIR");
}

std::filesystem::path prepareDir(const std::string& dir, const char* option) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw UsageError(std::string(option) + ": cannot create directory '" + dir + "'");
  return dir;
}

OffscreenGui::OffscreenGui() {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  // Qt wants a private runtime folder and warns on stderr when it has to pick one itself.
  if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
    const std::string dir = "/tmp/runtime-" + std::to_string(::getuid());
    ::mkdir(dir.c_str(), 0700);
    qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir));
  }
  app_ = std::make_unique<QApplication>(argc_, argv_);
}

OffscreenGui::~OffscreenGui() = default;

OutputFolders prepareOutput(const OutputOptions& o) {
  OutputFolders folders;
  if (!o.csv_dir.empty()) folders.csv = prepareDir(o.csv_dir, "--csv");
  if (!o.plots_dir.empty()) folders.plots = prepareDir(o.plots_dir, "--plots");
  return folders;
}

}  // namespace nacelle::sim
