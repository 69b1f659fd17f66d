// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/plot_keys.hpp"

#include <QAction>
#include <QApplication>
#include <QCursor>
#include <QKeyEvent>
#include <QWidget>
#include <algorithm>

#include "plots/live_plot.hpp"

namespace nacelle::ui {

PlotKeys::PlotKeys(QAction* pause, std::vector<LivePlot*> plots, QObject* parent)
    : QObject(parent), pause_(pause), plots_(std::move(plots)) {
  qApp->installEventFilter(this);
}

PlotKeys::~PlotKeys() {
  qApp->removeEventFilter(this);
}

bool PlotKeys::pointerOverPlots() const {
  if (QApplication::activePopupWidget() != nullptr) return false;  // a menu keeps its letters
  const QPoint pointer = QCursor::pos();
  const QWidget* under = QApplication::widgetAt(pointer);
  return std::any_of(plots_.begin(), plots_.end(), [&](LivePlot* p) {
    // Another window over the plot (a dialog, a floating dock) keeps its keys.
    return p->isVisible() && p->rect().contains(p->mapFromGlobal(pointer)) &&
           (under == nullptr || under->window() == p->QWidget::window());
  });
}

bool PlotKeys::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::ShortcutOverride && event->type() != QEvent::KeyPress)
    return QObject::eventFilter(watched, event);
  const auto* key = static_cast<QKeyEvent*>(event);
  if (key->key() != Qt::Key_P || (key->modifiers() & ~Qt::KeypadModifier) != Qt::NoModifier ||
      !pointerOverPlots())
    return QObject::eventFilter(watched, event);
  // Over the plots the key is theirs: the focus widget is told it overrides the shortcut (so
  // the action's own shortcut does not toggle a second time), then never sees the press.
  if (event->type() == QEvent::ShortcutOverride) {
    event->accept();
    return true;
  }
  if (!key->isAutoRepeat() && pause_->isEnabled()) pause_->trigger();
  return true;
}

}  // namespace nacelle::ui
