// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's event log: nacelle-rt's events and the console's own lines, whole (they wrap,
// never cut at the right edge), the last 5000 kept, shown through a text filter. GUI thread.

#include <QStringList>
#include <QWidget>

class QLineEdit;
class QPlainTextEdit;

namespace nacelle::ui {

class EventLog : public QWidget {
  Q_OBJECT

 public:
  explicit EventLog(QWidget* parent = nullptr);

  /// A line at the end; shown if it passes the filter.
  void append(const QString& line);
  /// Every line kept, filtered or not, oldest first.
  const QStringList& lines() const { return lines_; }

 private:
  void refilter();

  QPlainTextEdit* text_;
  QLineEdit* filter_;
  QStringList lines_;
};

}  // namespace nacelle::ui
