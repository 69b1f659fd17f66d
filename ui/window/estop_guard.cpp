// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/estop_guard.hpp"

#include <QApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWidget>
#include <algorithm>
#include <utility>

namespace nacelle::ui {

EstopGuard::EstopGuard(const std::vector<QWidget*>& buttons, std::function<void()> engage,
                       QObject* parent)
    : QObject(parent), buttons_(buttons.begin(), buttons.end()), engage_(std::move(engage)) {
  qApp->installEventFilter(this);
}

EstopGuard::~EstopGuard() {
  qApp->removeEventFilter(this);
}

bool EstopGuard::overButton(const QWidget* button, QObject* watched, const QPointF& global) const {
  if (button == nullptr || !button->isVisible()) return false;
  const QPoint at = global.toPoint();
  if (!button->rect().contains(button->mapFromGlobal(at))) return false;
  // A press given to another window (a pop-up, a dialog) is ours only where that window does
  // not cover the E-STOP: a click outside an open menu is a click on what the operator sees.
  auto* receiver = qobject_cast<QWidget*>(watched);
  if (receiver == nullptr) return false;  // the QWindow copy of a press the widget gets too
  QWidget* top = receiver->window();
  return top == button->window() || !top->frameGeometry().contains(at);
}

bool EstopGuard::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonDblClick: {
      const QPointF at = static_cast<QMouseEvent*>(event)->globalPosition();
      if (std::any_of(buttons_.begin(), buttons_.end(), [&](const QPointer<QWidget>& button) {
            return overButton(button, watched, at);
          }))
        engage_();
      break;
    }
    case QEvent::ShortcutOverride:
    case QEvent::KeyPress: {
      // ShortcutOverride comes first and reaches the focus object even where a menu would
      // eat the key press itself.
      auto* key = static_cast<QKeyEvent*>(event);
      if (key->key() == Qt::Key_Escape && !key->isAutoRepeat() && watched->isWidgetType())
        engage_();
      break;
    }
    default:
      break;
  }
  return false;  // the pop-up still closes, the button still shows its press
}

}  // namespace nacelle::ui
