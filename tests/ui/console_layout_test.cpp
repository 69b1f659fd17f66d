// SPDX-License-Identifier: GPL-3.0-or-later
// Nothing the operator clicks moves when a message appears or a state changes: every visible
// button of a panel keeps its place in the window across the panel's state changes, at
// 1366 × 768, offscreen against a real nacelle-rt.
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QAbstractScrollArea>
#include <QDockWidget>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QTabBar>
#include <algorithm>
#include <map>

#include "config/program_file.hpp"
#include "link/command_names.hpp"
#include "model/program_runner.hpp"
#include "panels/comparison_panel.hpp"
#include "panels/dextar_panel.hpp"
#include "panels/jog_panel.hpp"
#include "panels/program_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "plots/live_plot.hpp"
#include "support/console_fixture.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using testing::ConsoleFixture;

/// Every visible button of `panel`, by its text at the time, where it is in the window.
std::map<const QAbstractButton*, QRect> places(const QWidget* window, const QWidget* panel) {
  std::map<const QAbstractButton*, QRect> r;
  for (const QAbstractButton* b : panel->findChildren<QAbstractButton*>())
    if (b->isVisible()) r[b] = QRect(b->mapTo(window, QPoint(0, 0)), b->size());
  return r;
}

/// What moved between `before` and `now`, as "text: from → to" lines; empty when nothing.
std::string moved(const std::map<const QAbstractButton*, QRect>& before,
                  const std::map<const QAbstractButton*, QRect>& now) {
  std::string out;
  for (const auto& [b, rect] : before) {
    const auto it = now.find(b);
    if (it == now.end()) continue;  // hidden now: it cannot be clicked by mistake
    if (it->second != rect)
      out += b->text().toStdString() + ": y " + std::to_string(rect.y()) + " → " +
             std::to_string(it->second.y()) + ", x " + std::to_string(rect.x()) + " → " +
             std::to_string(it->second.x()) + "; ";
  }
  return out;
}

void showTab(MainWindow& window, const QString& title) {
  for (QTabBar* bar : window.findChildren<QTabBar*>())
    for (int i = 0; i < bar->count(); ++i)
      if (bar->tabText(i) == title) bar->setCurrentIndex(i);
  waitFor([] { return false; }, 100ms);
}

class ConsoleLayout : public ConsoleFixture {
 protected:
  void SetUp() override {
    startConsole({"--home", "1.1,-0.55,0.5"});
    if (HasFatalFailure()) return;
    enable();
  }
};

TEST_F(ConsoleLayout, ProgramRunAndPauseKeepTheirPlacesWhenItRuns) {
  showTab(*window_, "Program");
  ProgramPanel* panel = window_->programPanel();
  panel->setProgram(
      config::parseProgram("format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n"
                           "  - move: {pose: [1.2, -0.6, 0.3], duration: 1.5}\n"
                           "  - move: {pose: [1.1, -0.55, 0.5], duration: 1.5}\n",
                           "test.yaml"));
  waitFor([] { return false; }, 200ms);
  const auto before = places(window_.get(), panel);
  ASSERT_TRUE(panel->run()) << panel->message().toStdString();
  ASSERT_TRUE(
      waitFor([&] { return panel->runner().state() == ProgramRunner::State::kRunning; }, 1s));
  waitFor([] { return false; }, 300ms);
  EXPECT_EQ(moved(before, places(window_.get(), panel)), "") << "running";
  panel->pause();
  ASSERT_TRUE(
      waitFor([&] { return panel->runner().state() == ProgramRunner::State::kPaused; }, 3s));
  EXPECT_EQ(moved(before, places(window_.get(), panel)), "") << "paused";
  panel->abort();
  waitFor([] { return false; }, 300ms);
  EXPECT_EQ(moved(before, places(window_.get(), panel)), "") << "aborted";
}

TEST_F(ConsoleLayout, TheComparisonsButtonsKeepTheirPlacesWhenCompareStarts) {
  showTab(*window_, "Comparison");
  ComparisonPanel* panel = window_->robotPanel<ComparisonPanel>();
  waitFor([] { return false; }, 300ms);
  const auto before = places(window_.get(), panel);
  panel->compare(1);
  ASSERT_TRUE(replied(*connection_));
  ASSERT_TRUE(panel->comparing()) << panel->lastMessage().toStdString();
  waitFor([] { return false; }, 500ms);
  EXPECT_EQ(moved(before, places(window_.get(), panel)), "") << "comparing";
}

TEST_F(ConsoleLayout, TheJogAndTrajectoryButtonsKeepTheirPlacesWhenARefusalAppears) {
  showTab(*window_, "Trajectory");
  TrajectoryPanel* trajectory = window_->robotPanel<TrajectoryPanel>();
  const auto before = places(window_.get(), trajectory);
  // A refusal with a long reason, then one cleared by a good move.
  trajectory->runPreset(7);
  ASSERT_TRUE(replied(*connection_));
  EXPECT_TRUE(trajectory->lastMessage().startsWith("refused")) << "no such preset";
  waitFor([] { return false; }, 200ms);
  EXPECT_EQ(moved(before, places(window_.get(), trajectory)), "") << "refused";
  showTab(*window_, "Jog");
  JogPanel* jog = window_->jogPanel();
  const auto jog_before = places(window_.get(), jog);
  // A jog step with a step size beyond the stroke: refused, with its reason.
  QPushButton* step = jog->findChild<QPushButton*>("stepPlus0");
  ASSERT_NE(step, nullptr);
  for (int i = 0; i < 3; ++i) {
    QTest::mouseClick(step, Qt::LeftButton);
    waitFor([] { return false; }, 150ms);
  }
  EXPECT_EQ(moved(jog_before, places(window_.get(), jog)), "") << jog->reason().toStdString();
}

/// The part of `w` its scroll area does not show, in pixels of width (0: nothing clipped).
int clippedWidth(const QWidget* w) {
  for (const QWidget* p = w->parentWidget(); p != nullptr; p = p->parentWidget())
    if (const auto* area = qobject_cast<const QAbstractScrollArea*>(p))
      return std::max(
          0, w->mapTo(area->viewport(), QPoint(w->width(), 0)).x() - area->viewport()->width());
  return 0;
}

TEST_F(ConsoleLayout, AWiderLeftColumnGivesThePlotsLessWidthInsteadOfCuttingThem) {
  QDockWidget* machine = nullptr;
  for (QDockWidget* d : window_->findChildren<QDockWidget*>())
    if (d->windowTitle() == "Machine") machine = d;
  ASSERT_NE(machine, nullptr);
  // As far as the operator can drag it on a small screen, then on a large one.
  for (const auto& [screen, width] :
       {std::pair{QSize(1366, 768), 900}, {QSize(1920, 1080), 700}, {QSize(1920, 1080), 1400}}) {
    window_->resize(screen);
    window_->resizeDocks({machine}, {width}, Qt::Horizontal);
    waitFor([] { return false; }, 200ms);
    std::printf("%dx%d: left column %d px, plots %d px\n", screen.width(), screen.height(),
                machine->width(), window_->plots().front()->width());
    for (const LivePlot* plot : window_->plots()) {
      EXPECT_EQ(clippedWidth(plot), 0) << plot->objectName().toStdString()
                                       << " at a left column of " << machine->width() << " px";
      EXPECT_GE(plot->width(), 150) << "a plot squeezed to nothing";
    }
  }
}

/// What of the buttons in the left column's `tab` lies beyond its dock's view, sideways (behind
/// a horizontal scroll bar, where an operator does not look for Abort): "text: x..right of
/// width; " per button.
std::string cutOff(MainWindow& window, const QString& tab) {
  showTab(window, tab);
  std::string out;
  int docks = 0, buttons = 0;
  for (QDockWidget* d : window.findChildren<QDockWidget*>()) {
    if (d->windowTitle() != tab || window.dockWidgetArea(d) != Qt::LeftDockWidgetArea) continue;
    ++docks;
    QWidget* view = d->widget();  // the panel, or the scroll area it sits in
    QWidget* panel = view;
    if (auto* scroll = qobject_cast<QScrollArea*>(view)) {
      view = scroll->viewport();
      panel = scroll->widget();
    }
    for (const QAbstractButton* b : panel->findChildren<QAbstractButton*>()) {
      if (!b->isVisible()) continue;
      ++buttons;
      const QRect r(b->mapTo(view, QPoint(0, 0)), b->size());
      if (r.left() < 0 || r.right() >= view->width())
        out += b->text().toStdString() + ": " + std::to_string(r.left()) + ".." +
               std::to_string(r.right()) + " of " + std::to_string(view->width()) + "; ";
    }
  }
  // Found nothing to look at is no pass (a layout restored from another test, a renamed dock).
  if (docks != 1) out += "left-column docks titled so: " + std::to_string(docks) + "; ";
  if (buttons == 0) out += "no visible button; ";
  return out;
}

TEST_F(ConsoleLayout, EveryButtonOfTheLeftColumnIsInViewOnASmallScreen) {
  for (const char* tab : {"Connection", "Machine", "Trajectory", "Jog", "Strategy"})
    EXPECT_EQ(cutOff(*window_, tab), "") << tab;
}

class DextarConsoleLayout : public ConsoleFixture {};

TEST_F(DextarConsoleLayout, EveryButtonOfTheLeftColumnIsInViewOnASmallScreen) {
  startDextarConsole();
  if (HasFatalFailure()) return;
  MainWindow& window = *window_;
  RtConnection& connection = *connection_;
  waitFor([] { return false; }, 300ms);  // the status texts in, at their widths
  for (const char* tab : {"Connection", "Machine", "Crossing", "Jog"})
    EXPECT_EQ(cutOff(window, tab), "") << tab;

  // The state line's numbers change (η of the paper's blocking experiment): the crossing
  // panel's buttons stay where they were.
  showTab(window, "Crossing");
  const auto before = places(&window, window.robotPanel<DextarPanel>());
  ASSERT_FALSE(before.empty()) << "the crossing panel shows no button";
  const link::Command eta = link::settingsCommand({{"eta1", -2.5}, {"eta2", 2.5}});
  ASSERT_EQ(ask(connection, eta).status, link::ReplyStatus::kAccepted);
  ASSERT_TRUE(waitFor([&] { return connection.setting("eta1") == -2.5; }, 2s));
  waitFor([] { return false; }, 200ms);
  EXPECT_EQ(moved(before, places(&window, window.robotPanel<DextarPanel>())), "");
}

// The jog panel's rows sit one under the other at one spacing, whatever room the dock gives
// it: at 1366 × 768 DexTAR's had 50-px holes between the speed, the column heads and x (the
// spare height went to the rows of labels).
TEST_F(DextarConsoleLayout, TheJogRowsKeepOneSpacingWhateverTheDocksHeight) {
  startDextarConsole();
  if (HasFatalFailure()) return;
  showTab(*window_, "Jog");
  JogPanel* jog = window_->jogPanel();
  ASSERT_TRUE(waitFor([&] { return jog->isVisible(); }, 1s));
  // Each row's centre: the speed slider, the column heads, then each row of buttons.
  std::vector<int> rows;
  const auto centre = [&](const QWidget* w) { return w->mapTo(jog, w->rect().center()).y(); };
  for (const QSlider* s : jog->findChildren<QSlider*>()) rows.push_back(centre(s));
  for (const QLabel* l : jog->findChildren<QLabel*>())
    if (l->text() == "hold to jog") rows.push_back(centre(l));
  for (const QPushButton* b : jog->findChildren<QPushButton*>())
    if (b->isVisible() && b->text() == "+") rows.push_back(centre(b));
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  ASSERT_GE(rows.size(), 5u) << "speed, heads, x, y, motor 1, motor 2";
  std::vector<int> gaps;
  for (std::size_t i = 1; i < rows.size(); ++i) gaps.push_back(rows[i] - rows[i - 1]);
  const int smallest = *std::min_element(gaps.begin(), gaps.end());
  for (std::size_t i = 0; i < gaps.size(); ++i)
    EXPECT_LE(gaps[i], smallest + 12) << "the gap above row " << i + 1 << " of " << gaps.size();
}

}  // namespace
}  // namespace nacelle::ui
