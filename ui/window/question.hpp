// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A yes/no question that blocks nothing: the E-STOP and Esc keep working while it is open.
// GUI thread.

#include <QString>
#include <functional>

class QWidget;

namespace nacelle::ui {

/// Shows `text` with Yes and No (No the default) and returns at once; `answered(true)` on Yes,
/// (false) on No or when closed. `name` is the box's object name, for the tests.
void askQuestion(QWidget* parent, const QString& name, const QString& title, const QString& text,
                 std::function<void(bool)> answered);

}  // namespace nacelle::ui
