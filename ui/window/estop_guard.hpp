// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The E-STOP that nothing in the console can swallow. An application-wide event filter sees
// every press before a menu, a combo box's pop-up, a context menu or a dialog does: a press on
// the E-STOP button's area engages the e-stop even while a pop-up holds the mouse (the pop-up
// still closes), and Esc engages it on its first press from anywhere, whatever has the
// keyboard. Only a window that really covers the E-STOP at that point keeps the press for
// itself. GUI thread.

#include <QObject>
#include <QPointer>
#include <functional>

class QWidget;

namespace nacelle::ui {

class EstopGuard : public QObject {
  Q_OBJECT

 public:
  /// Guards `button` (the E-STOP), calling `engage` on each press; installs itself on qApp.
  /// `engage` may come more than once for one keystroke (its shortcut override, its key
  /// press, each parent it is passed up to): an e-stop request is idempotent, and a safety
  /// path that never skips is simpler to trust than one that tells repeats apart.
  EstopGuard(QWidget* button, std::function<void()> engage, QObject* parent = nullptr);
  ~EstopGuard() override;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool overButton(QObject* watched, const QPointF& global) const;

  QPointer<QWidget> button_;
  std::function<void()> engage_;
};

}  // namespace nacelle::ui
