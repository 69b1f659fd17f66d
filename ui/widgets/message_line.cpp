// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/message_line.hpp"

#include <QEvent>
#include <QPainter>
#include <QTextLayout>
#include <algorithm>

namespace nacelle::ui {

MessageLine::MessageLine(int lines, QWidget* parent, bool logged)
    : QWidget(parent), lines_(std::max(1, lines)), logged_(logged) {
  // As wide as the column gives, whatever the text; exactly `lines` high.
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  setFixedHeight(lines_ * fontMetrics().lineSpacing() + 2);
  colour_ = palette().color(QPalette::WindowText);
}

void MessageLine::setText(const QString& text) {
  if (text == text_) return;
  text_ = text;
  relayout();
  if (!text_.isEmpty() && logged_) emit said(text_);
}

void MessageLine::setTone(Tone tone) {
  switch (tone) {
    case Tone::kPlain:
      return setColour(palette().color(QPalette::WindowText));
    case Tone::kWarning:
      return setColour(QColor("#ffa726"));
    case Tone::kError:
      return setColour(QColor("#ef5350"));
    case Tone::kGood:
      return setColour(QColor("#66bb6a"));
  }
}

void MessageLine::setColour(const QColor& colour) {
  if (colour == colour_) return;
  colour_ = colour;
  update();
}

bool MessageLine::fits() const {
  return fits_;
}

QStringList MessageLine::shownLines() const {
  return shown_;
}

QSize MessageLine::sizeHint() const {
  return {120, height()};
}

QSize MessageLine::minimumSizeHint() const {
  return {40, height()};
}

void MessageLine::relayout() {
  shown_.clear();
  fits_ = true;
  const int width = std::max(1, contentsRect().width());
  if (!text_.isEmpty()) {
    // Word-wrap into at most lines_ lines; what is left goes, elided, on the last one.
    QString flat = text_;
    flat.replace('\n', ' ');
    QTextLayout layout(flat, font());
    QTextOption option;
    option.setWrapMode(QTextOption::WrapAtWordBoundaryOrAnywhere);
    layout.setTextOption(option);
    layout.beginLayout();
    int start = 0;
    for (int i = 0; i < lines_; ++i) {
      QTextLine line = layout.createLine();
      if (!line.isValid()) break;
      line.setLineWidth(width);
      start = line.textStart();
      if (i == lines_ - 1) break;  // the last line takes the rest, elided below if too long
      shown_ << flat.mid(line.textStart(), line.textLength()).trimmed();
      start = line.textStart() + line.textLength();
    }
    layout.endLayout();
    const QString rest = flat.mid(start).trimmed();
    if (!rest.isEmpty()) {
      const QString last = fontMetrics().elidedText(rest, Qt::ElideRight, width);
      fits_ = last == rest;
      shown_ << last;
    }
  }
  setToolTip(fits_ ? QString() : text_);
  update();
}

void MessageLine::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setPen(colour_);
  const QFontMetrics metrics = fontMetrics();
  const QRect r = contentsRect();
  for (int i = 0; i < shown_.size(); ++i)
    painter.drawText(r.left(), r.top() + 1 + i * metrics.lineSpacing() + metrics.ascent(),
                     shown_[i]);
}

void MessageLine::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  relayout();
}

void MessageLine::changeEvent(QEvent* event) {
  QWidget::changeEvent(event);
  if (event->type() == QEvent::FontChange) {
    setFixedHeight(lines_ * fontMetrics().lineSpacing() + 2);
    relayout();
  }
}

}  // namespace nacelle::ui
