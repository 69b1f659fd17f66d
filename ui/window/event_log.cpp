// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/event_log.hpp"

#include <QLineEdit>
#include <QPlainTextEdit>
#include <QVBoxLayout>

namespace nacelle::ui {

namespace {
constexpr int kKeptLines = 5000;
}  // namespace

EventLog::EventLog(QWidget* parent)
    : QWidget(parent), text_(new QPlainTextEdit(this)), filter_(new QLineEdit(this)) {
  // Long lines (paths, refusals) wrap, anywhere if they must: none is cut at the right edge.
  text_->setLineWrapMode(QPlainTextEdit::WidgetWidth);
  text_->setWordWrapMode(QTextOption::WrapAtWordBoundaryOrAnywhere);
  text_->setReadOnly(true);
  text_->setMaximumBlockCount(2000);
  filter_->setPlaceholderText("filter events (e.g. fault, rejected, gui)");
  filter_->setToolTip("Show only the events that contain this text");
  connect(filter_, &QLineEdit::textChanged, this, &EventLog::refilter);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(filter_);
  layout->addWidget(text_);
}

void EventLog::append(const QString& line) {
  lines_.append(line);
  if (lines_.size() > kKeptLines) lines_.removeFirst();
  if (filter_->text().isEmpty() || line.contains(filter_->text(), Qt::CaseInsensitive))
    text_->appendPlainText(line);
}

void EventLog::refilter() {
  text_->clear();
  const QString f = filter_->text();
  for (const QString& line : lines_)
    if (f.isEmpty() || line.contains(f, Qt::CaseInsensitive)) text_->appendPlainText(line);
}

}  // namespace nacelle::ui
