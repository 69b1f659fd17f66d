// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/save_dialog.hpp"
#include "window/question.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>

namespace nacelle::ui {

void askReplace(QWidget* parent, const QString& file, std::function<void(bool)> answered) {
  // QFileDialog's own overwrite question is an application-modal message box: it would
  // block the E-STOP. This one is modeless.
  askQuestion(parent, "replaceFileQuestion", "Replace file?",
              QString("%1 already exists. Replace it?").arg(file), std::move(answered));
}

void askSaveFile(QWidget* parent, const QString& title, const QString& file, const QString& filter,
                 std::function<void(const QString&)> chosen) {
  auto* dialog = new QFileDialog(parent, title, file, filter);
  dialog->setObjectName("saveFileDialog");
  dialog->setAcceptMode(QFileDialog::AcceptSave);
  // A native dialog may be modal anyway; the built-in overwrite question is.
  dialog->setOption(QFileDialog::DontUseNativeDialog);
  dialog->setOption(QFileDialog::DontConfirmOverwrite);
  dialog->setWindowModality(Qt::NonModal);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  QObject::connect(dialog, &QFileDialog::fileSelected, parent,
                   [parent, chosen = std::move(chosen)](const QString& name) {
                     if (name.isEmpty()) return;
                     if (QFileInfo::exists(name))
                       askReplace(parent, name, [name, chosen](bool yes) {
                         if (yes) chosen(name);
                       });
                     else
                       chosen(name);
                   });
  dialog->show();
}

}  // namespace nacelle::ui
