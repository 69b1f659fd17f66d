// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// QWidget::setStyleSheet re-polishes the widget on every call, even with the same sheet: at
// 30-50 Hz that is a measurable share of the GUI thread. Labels that change colour with the
// machine's state set it only when it changes. GUI thread.

#include <QString>
#include <QWidget>

namespace nacelle::ui {

inline void restyle(QWidget* widget, const QString& sheet) {
  if (widget->styleSheet() != sheet) widget->setStyleSheet(sheet);
}

}  // namespace nacelle::ui
