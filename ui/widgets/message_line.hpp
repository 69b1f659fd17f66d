// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A panel's message (a refusal, a fault, a status) in space reserved for it: always `lines`
// lines high whether it is empty or long, and never wider than its column, so that no button
// moves when a message comes or goes. A text that does not fit ends in "…"; the whole text is
// in the tooltip and, for messages, in the event log (the `said` signal). GUI thread.

#include <QColor>
#include <QString>
#include <QWidget>

namespace nacelle::ui {

class MessageLine : public QWidget {
  Q_OBJECT

 public:
  /// `lines` ≥ 1 lines reserved; `logged`: each new text goes to the event log.
  explicit MessageLine(int lines, QWidget* parent = nullptr, bool logged = true);

  void setText(const QString& text);
  void clear() { setText(QString()); }
  QString text() const { return text_; }
  /// What the message is, by its colour: plain, a warning (amber), an error (red), good news.
  enum class Tone { kPlain, kWarning, kError, kGood };
  void setTone(Tone tone);
  void setColour(const QColor& colour);
  bool logged() const { return logged_; }
  /// Whether the whole text fits in the reserved lines at the present width.
  bool fits() const;
  /// The lines as drawn at the present width (the last one elided if the text does not fit).
  QStringList shownLines() const;

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 signals:
  /// A new, non-empty text: the console writes it, whole, to the event log.
  void said(const QString& text);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  void relayout();

  QString text_;
  QStringList shown_;
  bool fits_ = true;
  int lines_;
  bool logged_;
  QColor colour_;
};

}  // namespace nacelle::ui
