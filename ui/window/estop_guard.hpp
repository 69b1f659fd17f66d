// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The E-STOP that nothing in the console can swallow. An application-wide event filter sees
// every press before a menu, a combo box's pop-up, a context menu or a dialog does: a press on
// an E-STOP button's area engages the e-stop even while a pop-up holds the mouse (the pop-up
// still closes), and Esc engages it on its first press from anywhere, whatever has the
// keyboard. Only a window that really covers an E-STOP at that point keeps the press for
// itself: hence an E-STOP where no pop-up of the console reaches (the menu bar's). GUI thread.

#include <QObject>
#include <QPointer>
#include <functional>
#include <vector>

class QWidget;

namespace nacelle::ui {

class EstopGuard : public QObject {
  Q_OBJECT

 public:
  /// Guards `buttons` (the E-STOPs), calling `engage` on each press; installs itself on qApp.
  /// `engage` may come more than once for one keystroke (its shortcut override, its key
  /// press, each parent it is passed up to): an e-stop request is idempotent, and a safety
  /// path that never skips is simpler to trust than one that tells repeats apart.
  EstopGuard(const std::vector<QWidget*>& buttons, std::function<void()> engage,
             QObject* parent = nullptr);
  ~EstopGuard() override;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool overButton(const QWidget* button, QObject* watched, const QPointF& global) const;

  std::vector<QPointer<QWidget>> buttons_;
  std::function<void()> engage_;
};

}  // namespace nacelle::ui
