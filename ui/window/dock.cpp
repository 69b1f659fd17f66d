// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/dock.hpp"

#include <QDockWidget>
#include <QMainWindow>
#include <QScrollArea>
#include <QScrollBar>
#include <QVBoxLayout>

namespace nacelle::ui {

QDockWidget* addDock(QMainWindow* window, const QString& title, QWidget* content,
                     Qt::DockWidgetArea area, Scroll scrolling, QWidget* footer) {
  auto* d = new QDockWidget(title, window);
  d->setObjectName(title);
  if (title == "Machine") {
    d->setWidget(content);  // the E-STOP is never scrolled out of view
  } else {
    // On a small screen a dock scrolls rather than forcing the window past the screen.
    auto* scroll = new QScrollArea(d);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    if (scrolling == Scroll::kVertical) {
      scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
      // No narrower than what it holds: with no horizontal bar, a narrower dock would cut
      // off the panel's right side (the plots' right axes, when the left column was widened).
      scroll->setMinimumWidth(content->minimumSizeHint().width() +
                              scroll->verticalScrollBar()->sizeHint().width());
    }
    scroll->setWidget(content);
    if (footer == nullptr) {
      d->setWidget(scroll);
    } else {
      auto* holder = new QWidget(d);
      auto* column = new QVBoxLayout(holder);
      column->setContentsMargins(0, 0, 0, 0);
      column->setSpacing(0);
      column->addWidget(scroll, 1);
      column->addWidget(footer);
      d->setWidget(holder);
    }
  }
  window->addDockWidget(area, d);
  return d;
}

QString panelTitle(const QWidget* w) {
  for (const QWidget* p = w; p != nullptr; p = p->parentWidget())
    if (const auto* d = qobject_cast<const QDockWidget*>(p)) return d->windowTitle();
  return w->objectName();
}

}  // namespace nacelle::ui
