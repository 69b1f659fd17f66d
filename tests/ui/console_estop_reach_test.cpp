// SPDX-License-Identifier: GPL-3.0-or-later
// The E-STOP in reach whatever the console has open (issue 38: the View menu dropped over the
// Machine panel's E-STOP and took the operator's click). On a 1366 × 768 screen and on a
// 1920 × 1080 one at 150 %, offscreen against a real nacelle-rt: every menu of the menu bar and
// its submenus, every combo box's pop-up and every context menu a right-click opens leaves the
// menu bar's E-STOP uncovered, and a click at its centre with that pop-up open latches the
// e-stop. The menu bar's E-STOP reads as one and moves nothing.
#include <gtest/gtest.h>

#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QScreen>
#include <QTimer>
#include <algorithm>
#include <functional>
#include <set>
#include <string>

#include "support/console_fixture.hpp"
#include "support/operator_screens.hpp"
#include "window/dock.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using testing::ConsoleFixture;

std::string text(const QRect& r) {
  return std::to_string(r.width()) + "×" + std::to_string(r.height()) + " at (" +
         std::to_string(r.x()) + ", " + std::to_string(r.y()) + ")";
}

using testing::OperatorScreen;
using testing::screenNamed;

/// Where `w` is, for a message: its panel, or the window's own part ("QMenuBar").
std::string where(const QWidget* w) {
  const QString panel = panelTitle(w);
  return (panel.isEmpty() ? QString("the window") : panel).toStdString() + "'s " +
         w->metaObject()->className();
}

class EstopInReach : public ConsoleFixture, public ::testing::WithParamInterface<OperatorScreen> {
 protected:
  void SetUp() override {
    QScreen* screen = screenNamed(GetParam().name);
    ASSERT_NE(screen, nullptr) << GetParam().name << ": a test built without OPERATOR_SCREENS";
    // The window as large as the screen lets it be, as an operator's console is.
    startConsole({"--home", "1.1,-0.55,0.5"}, screen->availableGeometry().size(), screen);
    if (HasFatalFailure()) return;
    ASSERT_EQ(window_->screen(), screen);
    ASSERT_DOUBLE_EQ(window_->devicePixelRatioF(), GetParam().pixel_ratio);
    enable();
  }

  QPushButton* estop() const { return window_->menuBarEstopButton(); }
  QRect estopOnScreen() const { return QRect(estop()->mapToGlobal(QPoint(0, 0)), estop()->size()); }
  QPoint inBar(const QMenuBar* bar, QPoint at) const { return bar->mapTo(window_.get(), at); }

  /// `popup`, open, leaves the E-STOP uncovered, and a click at the E-STOP's centre latches
  /// the e-stop and closes it; the robot is then reset and enabled again, for the next.
  void expectEstopThrough(QWidget* popup, const std::string& what) {
    ++checked_;
    const QRect covered = popup->frameGeometry();
    EXPECT_FALSE(covered.intersects(estopOnScreen()))
        << what << ": " << text(covered) << " over the E-STOP's " << text(estopOnScreen());
    ASSERT_EQ(state(), link::MachineState::kEnabled) << what;
    const QPoint centre = estop()->mapTo(window_.get(), estop()->rect().center());
    pressAt(centre);
    releaseAt(centre);
    const bool latched = waitFor([&] { return state() == link::MachineState::kEstop; }, 1s);
    EXPECT_TRUE(latched) << what << ": the click at the E-STOP's centre did not latch it";
    if (!latched) popup->close();  // taken by the pop-up: what is under it, for the next
    EXPECT_TRUE(waitFor([] { return QApplication::activePopupWidget() == nullptr; }, 1s))
        << what << " stayed open";
    if (latched) rearm();
  }

  /// Reset once the e-stop's stop is over, then Enable.
  void rearm() {
    QPushButton* reset = window_->machinePanel()->resetButton();
    ASSERT_TRUE(waitFor([&] { return reset->isEnabled(); }, 2s));
    QTest::mouseClick(reset, Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kDisabled; }, 2s));
    enable();
  }

  /// Right-clicks at `at` (in the window) as the window system delivers it; a context menu that
  /// opens is checked. A context menu runs its own event loop (exec()): the check runs from a
  /// timer inside it.
  void rightClickAt(QPoint at, const std::string& what) {
    QTimer check;
    check.setSingleShot(true);
    QObject::connect(&check, &QTimer::timeout, [&] {
      if (QWidget* popup = QApplication::activePopupWidget())
        expectEstopThrough(popup, "the context menu of " + what);
    });
    check.start(0);
    QTest::mousePress(windowHandle(), Qt::RightButton, {}, at);
    QApplication::processEvents();
    QTest::mouseRelease(windowHandle(), Qt::RightButton, {}, at);
    check.stop();
    if (QWidget* left_open = QApplication::activePopupWidget()) left_open->close();
  }

  int checked_ = 0;  ///< pop-ups checked so far
};

TEST_P(EstopInReach, EveryMenuOfTheMenuBarAndItsSubmenusLeaveItInReach) {
  QMenuBar* bar = window_->menuBar();
  int menus = 0;
  for (QAction* title : bar->actions()) {
    QMenu* menu = title->menu();
    if (menu == nullptr) continue;
    ++menus;
    const std::string name = title->text().remove('&').toStdString();
    // Opened as the operator opens it: a click on its title.
    const QPoint at = inBar(bar, bar->actionGeometry(title).center());
    const auto open = [&] {
      pressAt(at);
      releaseAt(at);
      return waitFor([&] { return QApplication::activePopupWidget() == menu; }, 1s);
    };
    ASSERT_TRUE(open()) << "the " << name << " menu did not open";
    expectEstopThrough(menu, "the " + name + " menu");
    for (QAction* item : menu->actions()) {
      QMenu* submenu = item->menu();
      if (submenu == nullptr) continue;
      ASSERT_TRUE(open()) << "the " << name << " menu did not open";
      menu->setActiveAction(item);
      QTest::keyClick(menu, Qt::Key_Right);
      ASSERT_TRUE(waitFor([&] { return QApplication::activePopupWidget() == submenu; }, 1s))
          << name << " → " << item->text().toStdString() << " did not open";
      expectEstopThrough(submenu, name + " → " + item->text().remove('&').toStdString());
    }
  }
  EXPECT_GE(menus, 4) << "File, Machine, View, Help";
}

TEST_P(EstopInReach, EveryComboBoxsPopUpLeavesItInReach) {
  const QList<QComboBox*> combos = window_->findChildren<QComboBox*>();
  ASSERT_GE(combos.size(), 4) << "the trajectory's and the comparison's";
  for (QComboBox* combo : combos) {
    // Hidden by its own panel until it has something to offer (Identify's channel, before a
    // result): no operator can open it.
    if (combo->isHidden()) continue;
    const std::string what = "the pop-up of " + panelTitle(combo).toStdString() + "'s " +
                             combo->currentText().toStdString();
    for (QWidget* p = combo; p != nullptr; p = p->parentWidget())
      if (auto* dock = qobject_cast<QDockWidget*>(p)) dock->raise();
    ASSERT_TRUE(waitFor([&] { return combo->isVisible(); }, 1s)) << what;
    combo->window()->activateWindow();
    combo->showPopup();
    ASSERT_TRUE(waitFor([] { return QApplication::activePopupWidget() != nullptr; }, 1s)) << what;
    expectEstopThrough(QApplication::activePopupWidget(), what);
  }
}

TEST_P(EstopInReach, EveryContextMenuLeavesItInReach) {
  // A right-click on every widget of every panel (each dock raised in turn), at its centre and
  // at its point nearest the E-STOP, where a menu opened there comes closest to it.
  std::set<std::pair<const QWidget*, int>> clicked;
  const QRect estop_rect(estop()->mapTo(window_.get(), QPoint(0, 0)), estop()->size());
  const QWidget* panel_estop = window_->machinePanel()->estopButton();
  for (QDockWidget* dock : window_->findChildren<QDockWidget*>()) {
    dock->raise();
    waitFor([] { return false; }, 50ms);
    for (QWidget* w : window_->findChildren<QWidget*>()) {
      if (!w->isVisible() || w == estop() || w == panel_estop) continue;
      if (qobject_cast<QAbstractSpinBox*>(w->parentWidget()) != nullptr) continue;  // its own
      const QRect r(w->mapTo(window_.get(), QPoint(0, 0)), w->size());
      QPoint nearest(std::clamp(estop_rect.left() - 1, r.left(), r.right()),
                     std::clamp(estop_rect.center().y(), r.top(), r.bottom()));
      if (estop_rect.contains(nearest)) nearest.setX(estop_rect.left() - 1);  // the bar itself
      int which = 0;
      for (const QPoint at : {r.center(), nearest}) {
        ++which;
        if (!r.contains(at) || window_->childAt(at) != w || !clicked.insert({w, which}).second)
          continue;
        rightClickAt(at, where(w));
        if (HasFatalFailure()) return;
      }
    }
  }
  EXPECT_GE(checked_, 3) << "the event log's, a field's, a scroll bar's context menu at least";
  std::printf("%d context menus checked\n", checked_);
}

TEST_P(EstopInReach, ReadsAsAnEstopAndMovesNothing) {
  QPushButton* b = estop();
  EXPECT_EQ(b->text(), "E-STOP");
  EXPECT_TRUE(b->font().bold());
  EXPECT_TRUE(b->isVisible());
  std::printf("menu bar %d px tall; its E-STOP %s\n", window_->menuBar()->height(),
              text(estopOnScreen()).c_str());
  // A target as wide as a hand finds at once, and the bar's height less its margins.
  EXPECT_GE(b->width(), 120);
  EXPECT_GE(b->height(), window_->menuBar()->height() - 6);
  EXPECT_TRUE(window_->rect().contains(QRect(b->mapTo(window_.get(), QPoint(0, 0)), b->size())))
      << "wholly in the window";
  // Red behind its text: a pixel between its border and its first letter.
  const QImage look = b->grab().toImage();
  const QColor behind = look.pixelColor(look.width() / 12, look.height() / 2);
  EXPECT_GT(behind.red(), 150) << behind.name().toStdString();
  EXPECT_LT(behind.green(), 80) << behind.name().toStdString();
  EXPECT_LT(behind.blue(), 80) << behind.name().toStdString();
  // The menu bar is as tall as its menus make it, and their titles where they would be
  // without the E-STOP: the docks under it and the menus' places did not move.
  QMenuBar* bar = window_->menuBar();
  QMenuBar plain;
  plain.setFont(bar->font());
  for (QAction* title : bar->actions()) plain.addAction(title->text());
  plain.resize(bar->width(), plain.sizeHint().height());
  EXPECT_EQ(bar->height(), plain.sizeHint().height());
  for (qsizetype i = 0; i < bar->actions().size(); ++i)
    EXPECT_EQ(bar->actionGeometry(bar->actions()[i]), plain.actionGeometry(plain.actions()[i]))
        << bar->actions()[i]->text().toStdString();
}

INSTANTIATE_TEST_SUITE_P(OperatorScreens, EstopInReach, testing::operatorScreens(),
                         testing::operatorScreenName);

}  // namespace
}  // namespace nacelle::ui
