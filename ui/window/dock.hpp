// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's docks: each panel in a dock named by its title, scrolled rather than forcing
// the window past a small screen (the Machine panel, with the E-STOP, never scrolls).

#include <QString>
#include <Qt>

class QDockWidget;
class QMainWindow;
class QWidget;

namespace nacelle::ui {

/// How a dock's panel scrolls when the dock is smaller than the panel.
enum class Scroll {
  kBoth,
  /// Vertically only: for a panel laid out to fit the column, whose last line holds its
  /// messages; a horizontal bar would sit over them ("archi-paper: done" was hidden under one
  /// at 1366 × 768, brought by the vertical bar's 12 px).
  kVertical,
};

/// `footer`, if any, sits under the scrolled panel, in view whatever its scroll (the jog's
/// reason: below the fold of a 1366 × 768 screen it was read only after scrolling).
QDockWidget* addDock(QMainWindow* window, const QString& title, QWidget* content,
                     Qt::DockWidgetArea area, Scroll scrolling = Scroll::kBoth,
                     QWidget* footer = nullptr);

/// The title of the dock that holds `w` ("Jog", "Machine"), or its object name.
QString panelTitle(const QWidget* w);

}  // namespace nacelle::ui
