// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A table as the operator sees it, written to CSV: its header row, then its rows' texts.

#include <QString>

class QTableWidget;

namespace nacelle::ui {

/// False, and `why` ("FILE: what the system said"), if the file cannot be written whole.
bool writeTableCsv(const QTableWidget& table, const QString& file, QString& why);

}  // namespace nacelle::ui
