// SPDX-License-Identifier: GPL-3.0-or-later
// The console's safety functions as an operator meets them, offscreen against a real
// nacelle-rt at 1366 × 768: a jog ends on its release wherever the panel has moved, and on
// everything that means the press is over; the E-STOP engages through an open menu, a combo
// box's pop-up and a context menu, and Esc on its first press; restarting nacelle-rt or quitting
// with the drives on asks first.
#include <gtest/gtest.h>

#include <csignal>

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QLabel>
#include <QLayout>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QStatusBar>
#include <QTabBar>
#include <QTest>
#include <QTimer>

#include "panels/jog_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "support/console_fixture.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using testing::ConsoleFixture;

QDockWidget* dockOf(MainWindow& window, const QString& title) {
  for (QDockWidget* d : window.findChildren<QDockWidget*>())
    if (d->windowTitle() == title) return d;
  return nullptr;
}

class ConsoleSafety : public ConsoleFixture {
 protected:
  void SetUp() override {
    startConsole({"--home", "1.1,-0.55,0.5"});
    if (HasFatalFailure()) return;
    enable();
    if (HasFatalFailure()) return;
    QDockWidget* jog = dockOf(*window_, "Jog");
    ASSERT_NE(jog, nullptr);
    jog->raise();
    ASSERT_TRUE(waitFor([&] { return window_->jogPanel()->isVisible(); }, 1s));
  }

  /// Holds x+ down with a press the window system delivers; the robot jogs.
  QPoint holdJog() {
    QPushButton* plus_x = window_->jogPanel()->button(0, +1);
    const QPoint at = inWindow(plus_x);
    pressAt(at);
    EXPECT_TRUE(plus_x->isDown());
    EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
    waitFor([] { return false; }, 300ms);
    EXPECT_EQ(state(), link::MachineState::kMoving) << "held: the panel refreshes the dead-man";
    return at;
  }

  /// The jog is over in the console at once, and in nacelle-rt the robot comes to rest.
  void expectJogEnds(const char* why) {
    EXPECT_FALSE(window_->jogPanel()->jogging()) << why;
    EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 1s)) << why;
  }
};

TEST_F(ConsoleSafety, AJogEndsOnItsReleaseAfterThePanelReflowedUnderThePointer) {
  const QPoint at = holdJog();
  // The panel's rows move down under the held press: the release lands beside the button.
  JogPanel* jog = window_->jogPanel();
  QMargins m = jog->layout()->contentsMargins();
  m.setTop(m.top() + 60);
  jog->layout()->setContentsMargins(m);
  ASSERT_TRUE(waitFor([&] { return inWindow(jog->button(0, +1)) != at; }, 1s));
  waitFor([] { return false; }, 100ms);
  releaseAt(at);
  expectJogEnds("released beside its button");
  waitFor([] { return false; }, 300ms);
  EXPECT_EQ(state(), link::MachineState::kEnabled) << "nothing refreshed it since";
}

TEST_F(ConsoleSafety, AJogWhoseButtonIsNoLongerDownStopsAtTheNextRefresh) {
  holdJog();
  // What Qt does with a release that lands off the button: it is no longer down, and no
  // released() comes. The refresh asks the button, not a flag, and stops.
  window_->jogPanel()->button(0, +1)->setDown(false);
  EXPECT_TRUE(waitFor([&] { return !window_->jogPanel()->jogging(); }, 200ms));
  expectJogEnds("its button is up");
  QTest::mouseRelease(windowHandle(), Qt::LeftButton);  // the mouse's own state, for the next
}

TEST_F(ConsoleSafety, APointerThatLeavesTheHeldButtonStopsTheJogAndTheReasonIsInView) {
  const QPoint at = holdJog();
  // Still pressed, dragged off the button: Qt lets it up, the jog stops, and says why.
  QTest::mouseMove(windowHandle(), at + QPoint(0, 120));
  EXPECT_TRUE(waitFor([&] { return !window_->jogPanel()->jogging(); }, 200ms));
  expectJogEnds("the pointer left its button");
  EXPECT_TRUE(window_->jogPanel()->reason().contains("the pointer left the button"))
      << "no reason: '" << window_->jogPanel()->reason().toStdString() << "'";
  QTest::mouseRelease(windowHandle(), Qt::LeftButton, {}, at + QPoint(0, 120));
  // The reason in view at 1366 × 768 without scrolling the panel (below its fold it was read
  // only after scrolling), and still in view with the panel scrolled to its end.
  auto* reason = window_->findChild<QWidget*>("jogReason");
  ASSERT_NE(reason, nullptr);
  EXPECT_EQ(reason->visibleRegion().boundingRect(), reason->rect())
      << "the reason is cut or hidden";
  for (QScrollArea* scroll : window_->findChildren<QScrollArea*>())
    if (scroll->widget() == window_->jogPanel()) scroll->verticalScrollBar()->setValue(1 << 20);
  QApplication::processEvents();
  EXPECT_EQ(reason->visibleRegion().boundingRect(), reason->rect()) << "scrolled out of view";
}

TEST_F(ConsoleSafety, AJogEndsWhenItsPanelIsHiddenOrAnotherKeyIsReleased) {
  const QPoint at = holdJog();
  // The operator picks another tab of the left column: the Jog panel goes out of sight.
  bool picked = false;
  for (QTabBar* bar : window_->findChildren<QTabBar*>())
    for (int i = 0; i < bar->count(); ++i)
      if (bar->tabText(i) == "Trajectory") {
        bar->setCurrentIndex(i);
        picked = true;
      }
  ASSERT_TRUE(picked);
  expectJogEnds("its panel went out of sight");
  releaseAt(at);
  dockOf(*window_, "Jog")->raise();
  ASSERT_TRUE(waitFor([&] { return window_->jogPanel()->isVisible(); }, 1s));
  holdJog();
  QTest::keyRelease(windowHandle(), Qt::Key_A);
  expectJogEnds("a key was released");
  releaseAt(inWindow(window_->jogPanel()->button(0, +1)));
}

class ConsoleEstop : public ConsoleFixture {
 protected:
  void SetUp() override {
    startConsole({"--home", "1.1,-0.55,0.5"});
    if (HasFatalFailure()) return;
    enable();
    if (HasFatalFailure()) return;
    // The robot moving: the paper's move from its start (a move to it first).
    window_->robotPanel<TrajectoryPanel>()->runPreset(0);
    ASSERT_TRUE(replied(*connection_));
    ASSERT_EQ(window_->robotPanel<TrajectoryPanel>()->lastMessage(), "running archi-paper");
    ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 2s));
  }

  QPoint estopCentre() const { return inWindow(window_->machinePanel()->estopButton()); }

  void expectEstop(const char* how) {
    EXPECT_TRUE(waitFor(
        [&] {
          return state() == link::MachineState::kEstop ||
                 connection_->status().estop_pid == ::getpid();
        },
        1s))
        << how;
    EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 1s)) << how;
  }
};

TEST_F(ConsoleEstop, APressOnTheEstopWhileTheViewMenuIsOpenEngagesIt) {
  QMenu* view = nullptr;
  for (QAction* a : window_->menuBar()->actions())
    if (a->text() == "&View") view = a->menu();
  ASSERT_NE(view, nullptr);
  view->popup(window_->mapToGlobal(QPoint(80, 30)));
  ASSERT_TRUE(waitFor([&] { return QApplication::activePopupWidget() == view; }, 1s));
  ASSERT_EQ(state(), link::MachineState::kMoving);
  // The part of the E-STOP that the menu leaves in view.
  QPushButton* estop = window_->machinePanel()->estopButton();
  const QPoint visible = estop->mapTo(window_.get(), QPoint(8, estop->height() / 2));
  ASSERT_FALSE(view->geometry().contains(window_->mapToGlobal(visible)));
  pressAt(visible);
  releaseAt(visible);
  expectEstop("the open menu swallowed the press");
  EXPECT_TRUE(waitFor([&] { return QApplication::activePopupWidget() == nullptr; }, 1s))
      << "the menu closes as well";
}

TEST_F(ConsoleEstop, APressOnTheEstopWhileAComboBoxPopUpIsOpenEngagesIt) {
  QComboBox* combo = nullptr;
  for (QComboBox* c : window_->findChildren<QComboBox*>())
    if (c->isVisibleTo(window_.get())) combo = c;
  ASSERT_NE(combo, nullptr);
  combo->window()->activateWindow();
  combo->showPopup();
  ASSERT_TRUE(waitFor([&] { return QApplication::activePopupWidget() != nullptr; }, 1s));
  pressAt(estopCentre());
  releaseAt(estopCentre());
  expectEstop("the combo box's pop-up swallowed the press");
}

TEST_F(ConsoleEstop, APressOnTheEstopWhileAContextMenuIsOpenEngagesIt) {
  auto* events = window_->findChild<QPlainTextEdit*>();
  ASSERT_NE(events, nullptr);
  QMenu* menu = events->createStandardContextMenu();
  menu->popup(events->mapToGlobal(QPoint(10, 10)));
  ASSERT_TRUE(waitFor([&] { return QApplication::activePopupWidget() == menu; }, 1s));
  pressAt(estopCentre());
  releaseAt(estopCentre());
  expectEstop("the context menu swallowed the press");
  delete menu;
}

TEST_F(ConsoleEstop, EscEngagesItOnTheFirstPressWithAMenuOpen) {
  QMenu* file = window_->menuBar()->actions().front()->menu();
  ASSERT_NE(file, nullptr);
  file->popup(window_->mapToGlobal(QPoint(10, 30)));
  ASSERT_TRUE(waitFor([&] { return QApplication::activePopupWidget() == file; }, 1s));
  QTest::keyClick(file, Qt::Key_Escape);
  expectEstop("Esc only closed the menu");
}

TEST_F(ConsoleEstop, APressOnAMenuThatCoversTheEstopIsTheMenusOwn) {
  // A window really over the E-STOP keeps its press: the operator clicked what is on top.
  QMenu menu;
  menu.addAction("nothing");
  menu.setMinimumSize(400, 300);
  menu.popup(window_->mapToGlobal(estopCentre() - QPoint(200, 150)));
  ASSERT_TRUE(waitFor([&] { return QApplication::activePopupWidget() == &menu; }, 1s));
  ASSERT_TRUE(menu.geometry().contains(window_->mapToGlobal(estopCentre())));
  pressAt(estopCentre());
  waitFor([] { return false; }, 200ms);
  EXPECT_NE(state(), link::MachineState::kEstop);
  menu.close();
}

/// The Restart (Reconnect) question once it shows, else nullptr after a second.
QMessageBox* restartQuestion(MainWindow& window) {
  QMessageBox* question = nullptr;
  waitFor(
      [&] {
        question = window.findChild<QMessageBox*>("restartQuestion");
        return question != nullptr && question->isVisible();
      },
      1s);
  return question != nullptr && question->isVisible() ? question : nullptr;
}

// A nacelle-rt that stops answering (here SIGSTOPped for 0.7 s: a host stalled, a debugger):
// the console once waited up to 3 s in each request, painting nothing and taking no click, the
// E-STOP's included. Now the window goes on, says it is waiting, and the E-STOP gets through.
TEST_F(ConsoleSafety, AStalledRtLeavesTheWindowPaintingAndTheEstopWorking) {
  QStatusBar* bar = window_->statusBar();
  const auto barSays = [bar](const QString& what) {
    for (const QLabel* label : bar->findChildren<QLabel*>())
      if (label->text().contains(what)) return true;
    return false;
  };
  ASSERT_EQ(::kill(rt_->pid(), SIGSTOP), 0);
  // A request nacelle-rt cannot answer while it is stopped: the preset, from the panel.
  window_->robotPanel<TrajectoryPanel>()->runPreset(0);
  ASSERT_EQ(connection_->pendingReplies(), 1u);
  // The event loop keeps turning: the longest gap between two 10 ms ticks, over 450 ms.
  QElapsedTimer clock, since_tick;
  clock.start();
  since_tick.start();
  qint64 longest_gap = 0;
  QTimer ticker;
  QObject::connect(&ticker, &QTimer::timeout,
                   [&] { longest_gap = std::max(longest_gap, since_tick.restart()); });
  ticker.start(10);
  ASSERT_TRUE(waitFor([&] { return barSays("waiting for nacelle-rt"); }, 600ms))
      << "the status bar says why nothing answers";
  waitFor([&] { return clock.elapsed() >= 450; }, 1s);
  EXPECT_LT(longest_gap, 100) << "the GUI thread waited for nacelle-rt";
  EXPECT_EQ(connection_->pendingReplies(), 1u) << "still no reply";
  // The operator presses the E-STOP: taken at once, written to the segment for the RT.
  QElapsedTimer press;
  press.start();
  QTest::mouseClick(window_->machinePanel()->estopButton(), Qt::LeftButton);
  EXPECT_LT(press.elapsed(), 100);
  ASSERT_EQ(::kill(rt_->pid(), SIGCONT), 0);
  EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 2s))
      << "the E-STOP pressed while nacelle-rt was stopped latches when it runs";
  EXPECT_TRUE(replied(*connection_, 2s));
  EXPECT_TRUE(waitFor([&] { return !barSays("waiting for nacelle-rt"); }, 2s));
}

TEST_F(ConsoleSafety, ReconnectingToAnRtThisConsoleDidNotStartAsksSaysSoAndDoesIt) {
  // This console attached to a running nacelle-rt: it cannot restart it, and does not say so.
  auto* restart = window_->findChild<QAction*>("restartAction");
  ASSERT_NE(restart, nullptr);
  ASSERT_TRUE(waitFor([&] { return restart->text() == "Reconnect to nacelle-rt"; }, 2s))
      << restart->text().toStdString();
  auto* button = window_->findChild<QPushButton*>("restartButton");
  ASSERT_NE(button, nullptr);
  EXPECT_EQ(button->text(), "Reconnect to nacelle-rt");
  const qint64 pid = connection_->rtPid();
  restart->trigger();
  QMessageBox* question = restartQuestion(*window_);
  ASSERT_NE(question, nullptr) << "reconnected with the drives on without a word";
  EXPECT_TRUE(question->text().contains("enabled")) << question->text().toStdString();
  EXPECT_TRUE(question->text().contains("leaves it running")) << question->text().toStdString();
  QTest::mouseClick(question->button(QMessageBox::No), Qt::LeftButton);
  waitFor([] { return false; }, 300ms);
  EXPECT_EQ(connection_->rtPid(), pid);
  EXPECT_EQ(state(), link::MachineState::kEnabled);
  // Yes does what it said: the same nacelle-rt, the drives still on.
  restart->trigger();
  question = restartQuestion(*window_);
  ASSERT_NE(question, nullptr);
  QTest::mouseClick(question->button(QMessageBox::Yes), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return connection_->connected(); }, 3s));
  EXPECT_EQ(connection_->rtPid(), pid);
  waitFor([] { return false; }, 200ms);
  EXPECT_EQ(state(), link::MachineState::kEnabled);
}

TEST_F(ConsoleSafety, AnOpenRestartQuestionSaysTheStateAsItIsNow) {
  auto* restart = window_->findChild<QAction*>("restartAction");
  ASSERT_NE(restart, nullptr);
  restart->trigger();
  QMessageBox* question = restartQuestion(*window_);
  ASSERT_NE(question, nullptr);
  EXPECT_TRUE(question->text().contains("is enabled")) << question->text().toStdString();
  // An e-stop latches while it is open (the E-STOP stays in reach): the question follows.
  QTest::mouseClick(window_->machinePanel()->estopButton(), Qt::LeftButton);
  EXPECT_TRUE(waitFor([&] { return question->text().contains("is e-stop"); }, 2s))
      << question->text().toStdString();
  QTest::mouseClick(question->button(QMessageBox::No), Qt::LeftButton);
}

/// Ctrl+Q as the operator presses it, to what has the keyboard in the window.
void pressQuit(MainWindow& window) {
  window.activateWindow();
  ASSERT_TRUE(waitFor([&] { return window.isActiveWindow(); }, 1s));
  QWidget* keyboard = window.focusWidget() != nullptr ? window.focusWidget() : &window;
  QTest::keyClick(keyboard, Qt::Key_Q, Qt::ControlModifier);
}

/// The quit question once it shows, else nullptr after `wait`.
QMessageBox* quitQuestion(MainWindow& window, std::chrono::milliseconds wait = 1s) {
  QMessageBox* question = nullptr;
  waitFor(
      [&] {
        question = window.findChild<QMessageBox*>("quitQuestion");
        return question != nullptr && question->isVisible();
      },
      wait);
  return question != nullptr && question->isVisible() ? question : nullptr;
}

TEST_F(ConsoleSafety, QuittingWithTheDrivesOnAsksFirstAndNoKeepsTheConsole) {
  pressQuit(*window_);
  if (HasFatalFailure()) return;
  QMessageBox* question = quitQuestion(*window_);
  ASSERT_NE(question, nullptr) << "quit an enabled robot's console without a word";
  EXPECT_TRUE(question->text().contains("enabled")) << question->text().toStdString();
  EXPECT_TRUE(window_->isVisible()) << "it asks before it closes";
  EXPECT_FALSE(question->isModal()) << "the E-STOP stays in reach";
  QTest::mouseClick(question->button(QMessageBox::No), Qt::LeftButton);
  waitFor([] { return false; }, 300ms);
  EXPECT_TRUE(window_->isVisible());
  EXPECT_EQ(state(), link::MachineState::kEnabled);
  pressQuit(*window_);
  if (HasFatalFailure()) return;
  question = quitQuestion(*window_);
  ASSERT_NE(question, nullptr) << "asked once only";
  QTest::mouseClick(question->button(QMessageBox::Yes), Qt::LeftButton);
  EXPECT_TRUE(waitFor([&] { return !window_->isVisible(); }, 1s)) << "Yes quits";
}

TEST_F(ConsoleSafety, EscWhileTheQuitQuestionIsOpenEngagesTheEstop) {
  pressQuit(*window_);
  if (HasFatalFailure()) return;
  QMessageBox* question = quitQuestion(*window_);
  ASSERT_NE(question, nullptr);
  QTest::keyClick(question, Qt::Key_Escape);
  EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 1s));
  EXPECT_TRUE(window_->isVisible()) << "Esc is No, never Quit";
}

TEST_F(ConsoleSafety, QuittingWithTheDrivesOffDoesNotAsk) {
  QTest::mouseClick(window_->machinePanel()->disableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kDisabled; }, 2s));
  pressQuit(*window_);
  if (HasFatalFailure()) return;
  EXPECT_TRUE(waitFor([&] { return !window_->isVisible(); }, 1s));
  EXPECT_EQ(quitQuestion(*window_, 100ms), nullptr);
}

}  // namespace
}  // namespace nacelle::ui
