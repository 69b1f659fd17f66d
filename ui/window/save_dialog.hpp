// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// "Save as…" for the console: a file dialog that blocks nothing, so the E-STOP button and the
// Esc shortcut of the window behind it keep working while it is open. An existing file is
// replaced only after the operator says so, in a question that blocks nothing either.
// GUI thread.

#include <QString>
#include <functional>

class QWidget;

namespace nacelle::ui {

/// Shows the dialog and returns at once; `chosen` gets the file once the operator has picked
/// it (and agreed to replace it if it exists). Nothing happens if the dialog is cancelled.
void askSaveFile(QWidget* parent, const QString& title, const QString& file, const QString& filter,
                 std::function<void(const QString&)> chosen);

/// "`file` already exists. Replace it?", modeless; `answered(true)` on Yes, (false) on No.
void askReplace(QWidget* parent, const QString& file, std::function<void(bool)> answered);

}  // namespace nacelle::ui
