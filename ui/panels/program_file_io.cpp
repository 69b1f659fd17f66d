// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/program_file_io.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QSaveFile>

#include "config/program_file.hpp"
#include "window/save_dialog.hpp"

namespace nacelle::ui {

void askOpenProgram(QWidget* parent, std::function<void(const QString&)> chosen) {
  // Modeless, like every dialog of the console: the E-STOP stays in reach.
  auto* dialog =
      new QFileDialog(parent, "Open program", QString(), "Nacelle programs (*.yaml *.yml)");
  dialog->setObjectName("openProgramDialog");
  dialog->setFileMode(QFileDialog::ExistingFile);
  dialog->setOption(QFileDialog::DontUseNativeDialog);
  dialog->setWindowModality(Qt::NonModal);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  QObject::connect(dialog, &QFileDialog::fileSelected, parent,
                   [chosen = std::move(chosen)](const QString& file) {
                     if (!file.isEmpty()) chosen(file);
                   });
  dialog->show();
}

void askSaveProgram(QWidget* parent, std::function<void(const QString&)> chosen) {
  askSaveFile(parent, "Save program", "program.yaml", "Nacelle programs (*.yaml *.yml)",
              std::move(chosen));
}

ProgramFileOutcome readProgramFile(const QString& file, const std::string& robot,
                                   program::Program& program) {
  try {
    program = config::loadProgram(file.toStdString(), robot);
  } catch (const config::ConfigError& e) {
    return {false, QString("cannot open: %1").arg(e.what())};
  }
  return {true, QString("opened %1").arg(QFileInfo(file).fileName())};
}

ProgramFileOutcome writeProgramFile(const program::Program& program, const QString& file) {
  // Written whole or not at all: a failed save never leaves half a program behind.
  QSaveFile out(file);
  const std::string yaml = config::programYaml(program);
  if (!out.open(QIODevice::WriteOnly) ||
      out.write(yaml.data(), static_cast<qint64>(yaml.size())) !=
          static_cast<qint64>(yaml.size()) ||
      !out.commit())
    return {false, QString("cannot save %1: %2").arg(file, out.errorString())};
  return {true, QString("saved %1").arg(QFileInfo(file).fileName())};
}

}  // namespace nacelle::ui
