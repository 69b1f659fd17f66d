// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/question.hpp"

#include <QMessageBox>
#include <utility>

namespace nacelle::ui {

void askQuestion(QWidget* parent, const QString& name, const QString& title, const QString& text,
                 std::function<void(bool)> answered) {
  // QMessageBox::question() is application-modal: it would block the E-STOP.
  auto* question = new QMessageBox(QMessageBox::Warning, title, text,
                                   QMessageBox::Yes | QMessageBox::No, parent);
  question->setObjectName(name);
  question->setDefaultButton(QMessageBox::No);
  question->setWindowModality(Qt::NonModal);
  question->setAttribute(Qt::WA_DeleteOnClose);
  QObject::connect(question, &QMessageBox::finished, parent,
                   [question, answered = std::move(answered)](int) {
                     answered(question->clickedButton() == question->button(QMessageBox::Yes));
                   });
  question->show();
}

}  // namespace nacelle::ui
