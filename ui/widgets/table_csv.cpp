// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/table_csv.hpp"

#include <QFile>
#include <QTableWidget>
#include <QTextStream>

namespace nacelle::ui {

bool writeTableCsv(const QTableWidget& table, const QString& file, QString& why) {
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Text)) {
    why = QString("%1: %2").arg(file, out.errorString());
    return false;
  }
  QTextStream text(&out);
  for (int c = 0; c < table.columnCount(); ++c)
    text << (c ? "," : "") << table.horizontalHeaderItem(c)->text();
  text << "\n";
  for (int r = 0; r < table.rowCount(); ++r) {
    for (int c = 0; c < table.columnCount(); ++c)
      text << (c ? "," : "") << (table.item(r, c) ? table.item(r, c)->text() : QString());
    text << "\n";
  }
  text.flush();
  // A full disk shows only here: the stream's status or the file's error, not the open.
  if (text.status() != QTextStream::Ok || out.error() != QFileDevice::NoError) {
    why = QString("%1: %2").arg(file, out.errorString());
    return false;
  }
  return true;
}

}  // namespace nacelle::ui
