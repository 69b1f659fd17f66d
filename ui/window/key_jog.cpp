// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/key_jog.hpp"

#include <QApplication>
#include <QKeyEvent>

#include "panels/jog_panel.hpp"

namespace nacelle::ui {

KeyJog::KeyJog(JogPanel* jog, QObject* parent) : QObject(parent), jog_(jog) {
  qApp->installEventFilter(this);
}

bool KeyJog::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress && event->type() != QEvent::KeyRelease)
    return QObject::eventFilter(watched, event);
  auto* key = static_cast<QKeyEvent*>(event);
  // The held key's repeats are the jog's continuation, not new presses.
  if (key->isAutoRepeat()) return key_ != 0 && key->key() == key_;
  int axis = -1, direction = 0;
  switch (key->key()) {
    case Qt::Key_Left:
      axis = 0;
      direction = -1;
      break;
    case Qt::Key_Right:
      axis = 0;
      direction = 1;
      break;
    case Qt::Key_Down:
      axis = 1;
      direction = -1;
      break;
    case Qt::Key_Up:
      axis = 1;
      direction = 1;
      break;
    case Qt::Key_PageDown:
      axis = 2;
      direction = -1;
      break;
    case Qt::Key_PageUp:
      axis = 2;
      direction = 1;
      break;
    default:
      break;
  }
  if (axis < 0 || !jog_->hasAxis(axis)) return QObject::eventFilter(watched, event);
  if (event->type() == QEvent::KeyPress && (key->modifiers() & Qt::ControlModifier) &&
      !jog_->jogging()) {
    key_ = key->key();
    jog_->startJog(axis, direction, JogPanel::Hold::kKey);
    return true;
  }
  if (event->type() == QEvent::KeyRelease && key->key() == key_) {
    key_ = 0;
    jog_->stopJog();
    return true;
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace nacelle::ui
