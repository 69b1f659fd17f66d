// SPDX-License-Identifier: GPL-3.0-or-later
// The console read at a glance (issue 38), on a 1366 × 768 screen and on a 1920 × 1080 one at
// 150 %, offscreen against a real nacelle-rt: every value axis of the live plots with at least
// three labelled ticks that do not overlap, at the heights the console gives its plots.
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QScreen>
#include <QStyleOptionComboBox>
#include <QTableWidget>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "panels/comparison_panel.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "plots/live_plot.hpp"
#include "support/console_fixture.hpp"
#include "support/operator_screens.hpp"
#include "widgets/eliding_combo_box.hpp"
#include "window/dock.hpp"

#include <qcustomplot.h>

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using testing::ConsoleFixture;

using testing::OperatorScreen;
using testing::screenNamed;

class ReadAtAGlance : public ConsoleFixture, public ::testing::WithParamInterface<OperatorScreen> {
 protected:
  void SetUp() override {
    QScreen* screen = screenNamed(GetParam().name);
    ASSERT_NE(screen, nullptr) << GetParam().name << ": a test built without OPERATOR_SCREENS";
    startConsole({"--home", "1.1,-0.55,0.5"}, screen->availableGeometry().size(), screen);
    if (HasFatalFailure()) return;
    ASSERT_DOUBLE_EQ(window_->devicePixelRatioF(), GetParam().pixel_ratio);
  }

  /// Every value axis of `plot` (the right one if shown): three ticks inside its range at
  /// least, a label's height apart.
  void expectReadableValueAxes(LivePlot* plot, const std::string& when) {
    QCustomPlot* qcp = plot->plot();
    for (QCPAxis* axis : {qcp->yAxis, qcp->yAxis2}) {
      if (!axis->visible()) continue;
      const int line = QFontMetrics(axis->tickLabelFont()).height();
      int inside = 0;
      double previous = std::numeric_limits<double>::quiet_NaN();
      double closest = std::numeric_limits<double>::infinity();
      for (const double tick : axis->tickVector()) {
        if (!axis->range().contains(tick)) continue;
        ++inside;
        const double y = axis->coordToPixel(tick);
        if (std::isfinite(previous)) closest = std::min(closest, std::abs(y - previous));
        previous = y;
      }
      const std::string what =
          when + ": " + qcp->legend->elementAt(0)->property("text").toString().toStdString() +
          " (axis rect " + std::to_string(qcp->axisRect()->height()) + " px high, range " +
          std::to_string(axis->range().lower) + " to " + std::to_string(axis->range().upper) + ")";
      EXPECT_GE(inside, 3) << what;
      EXPECT_GE(closest, line) << what << ": labels overlap";
    }
  }

  /// The plots as the console's event loop draws them, for `time`.
  void run(std::chrono::milliseconds time) {
    waitFor([] { return false; }, time);
    for (LivePlot* p : window_->plots()) p->plot()->replot(QCustomPlot::rpImmediateRefresh);
    QApplication::processEvents();
  }
};

TEST_P(ReadAtAGlance, EveryValueAxisShowsThreeLabelledTicksAtRestAndInAJog) {
  enable();
  run(600ms);
  for (LivePlot* p : window_->plots()) expectReadableValueAxes(p, "at rest");
  // A jog: the tracking error and velocity plots during a move (the ones reported with "0"
  // alone).
  window_->jogPanel()->startJog(0, 1);
  run(500ms);
  for (LivePlot* p : window_->plots()) expectReadableValueAxes(p, "in a jog");
  window_->jogPanel()->stopJog();
  // The comparison's overlays, on their tab.
  for (QDockWidget* d : window_->findChildren<QDockWidget*>())
    if (d->windowTitle() == "Comparison") d->raise();
  run(500ms);
  for (LivePlot* p : window_->robotPanel<ComparisonPanel>()->findChildren<LivePlot*>()) {
    p->plot()->replot(QCustomPlot::rpImmediateRefresh);
    expectReadableValueAxes(p, "comparison tab");
  }
}

TEST_P(ReadAtAGlance, TheComparisonTablesShowEveryRowWhole) {
  for (QDockWidget* d : window_->findChildren<QDockWidget*>())
    if (d->windowTitle() == "Comparison") d->raise();
  ComparisonPanel* panel = window_->robotPanel<ComparisonPanel>();
  ASSERT_TRUE(waitFor([&] { return panel->isVisible(); }, 1s));
  waitFor([] { return false; }, 200ms);
  for (QTableWidget* table : {panel->liveTable(), panel->measuredTable()}) {
    const QRect view = table->viewport()->rect();
    for (int row = 0; row < table->rowCount(); ++row) {
      const QRect cell = table->visualRect(table->model()->index(row, 0));
      EXPECT_TRUE(view.contains(cell))
          << table->toolTip().toStdString() << ": row " << row + 1 << " of " << table->rowCount()
          << " at y " << cell.top() << "-" << cell.bottom() << " in a viewport " << view.height()
          << " px high";
    }
  }
}

TEST_P(ReadAtAGlance, ThePausedBadgeAndTheCursorCoverNoLegendNorAxisLabels) {
  window_->setPlotsPaused(true);
  std::vector<LivePlot*> plots = window_->plots();
  for (QDockWidget* d : window_->findChildren<QDockWidget*>())
    if (d->windowTitle() == "Comparison") d->raise();
  waitFor([] { return false; }, 200ms);
  for (LivePlot* p : window_->robotPanel<ComparisonPanel>()->findChildren<LivePlot*>()) {
    p->setPaused(true);
    plots.push_back(p);
  }
  for (LivePlot* p : plots) {
    if (!p->isVisible()) continue;
    QCustomPlot* qcp = p->plot();
    qcp->replot(QCustomPlot::rpImmediateRefresh);
    const std::string name = qcp->legend->elementAt(0)->property("text").toString().toStdString();
    const auto* badge = qcp->findChild<QLabel*>("pausedBadge");
    ASSERT_NE(badge, nullptr);
    for (int i = 0; i < qcp->legend->elementCount(); ++i)
      if (QCPLayoutElement* entry = qcp->legend->elementAt(i)) {
        EXPECT_FALSE(badge->geometry().intersects(entry->outerRect()))
            << name << ": the PAUSED badge covers legend entry " << i;
      }
    // The cursor at the plot's middle, the text inside the data's rect.
    p->setCursorTime(0.5 * (qcp->xAxis->range().lower + qcp->xAxis->range().upper));
    const auto* cursor = qcp->findChild<QLabel*>("plotCursor");
    ASSERT_NE(cursor, nullptr);
    EXPECT_TRUE(qcp->axisRect()->rect().contains(cursor->geometry()))
        << name << ": the cursor box leaves the data's rect (over the axes' labels)";
  }
}

TEST_P(ReadAtAGlance, AfterResetLayoutTheEstopSitsWhereItWasAtFirstStart) {
  QApplication::processEvents();
  QPushButton* estop = window_->machinePanel()->estopButton();
  const QRect first(estop->mapTo(window_.get(), QPoint(0, 0)), estop->size());
  QAction* reset = nullptr;
  for (QAction* menu : window_->menuBar()->actions())
    if (menu->menu() != nullptr)
      for (QAction* a : menu->menu()->actions())
        if (a->text().remove('&') == "Reset layout") reset = a;
  ASSERT_NE(reset, nullptr);
  reset->trigger();
  waitFor([] { return false; }, 100ms);
  const QRect after(estop->mapTo(window_.get(), QPoint(0, 0)), estop->size());
  EXPECT_EQ(after, first) << "the E-STOP moved from y " << first.top() << " to y " << after.top();
}

TEST_P(ReadAtAGlance, EveryComboBoxShowsItsTextWholeOrEndingInAnEllipsisWithItWholeInItsTooltip) {
  QApplication::processEvents();
  int checked = 0;
  for (QComboBox* box : window_->findChildren<QComboBox*>()) {
    if (!box->isVisible() || box->visibleRegion().isEmpty() || box->currentText().isEmpty())
      continue;
    ++checked;
    QStyleOptionComboBox option;
    option.initFrom(box);
    option.editable = box->isEditable();
    const QRect field = box->style()->subControlRect(QStyle::CC_ComboBox, &option,
                                                     QStyle::SC_ComboBoxEditField, box);
    const std::string what =
        panelTitle(box).toStdString() + "'s box \"" + box->currentText().toStdString() + "\"";
    if (box->fontMetrics().horizontalAdvance(box->currentText()) <= field.width() - 2) continue;
    // Too wide for its box: drawn ending in "…", the whole text in the tooltip.
    const auto* eliding = qobject_cast<ElidingComboBox*>(box);
    ASSERT_NE(eliding, nullptr) << what << " is cut mid-word in a " << field.width() << "-px field";
    EXPECT_TRUE(eliding->shownText().endsWith(QChar(0x2026))) << what;
    EXPECT_TRUE(box->toolTip().contains(box->currentText())) << what << ": not in the tooltip";
  }
  EXPECT_GT(checked, 0);
}

TEST_P(ReadAtAGlance, EveryLabelOfEveryPanelIsWholeOrEndsInAnEllipsisWithItWholeInItsTooltip) {
  // Each dock raised in turn (a tab shows one panel at a time), every label it shows: plain
  // text within its width (wrapped: within its height), or ending in "…" with a tooltip.
  int checked = 0;
  std::vector<std::string> cut;
  for (QDockWidget* dock : window_->findChildren<QDockWidget*>()) {
    dock->raise();
    waitFor([] { return false; }, 60ms);
    for (const QLabel* label : dock->findChildren<QLabel*>()) {
      const QString text = label->text();
      if (!label->isVisible() || label->visibleRegion().isEmpty() || text.isEmpty() ||
          Qt::mightBeRichText(text) || !label->pixmap().isNull())
        continue;
      ++checked;
      const QRect room = label->contentsRect();
      const QFontMetrics metrics = label->fontMetrics();
      bool whole = true;
      if (label->wordWrap()) {
        whole = label->heightForWidth(room.width()) <= room.height() + 2;
      } else {
        for (const QString& line : text.split('\n'))
          whole = whole && metrics.horizontalAdvance(line) <= room.width() + 1;
        whole = whole && static_cast<int>(text.count('\n') + 1) * metrics.lineSpacing() <=
                             room.height() + metrics.leading() + 2;
      }
      if (whole) continue;
      if (text.endsWith(QChar(0x2026)) && !label->toolTip().isEmpty()) continue;
      cut.push_back(panelTitle(label).toStdString() + ": \"" + text.toStdString() + "\" (" +
                    std::to_string(metrics.horizontalAdvance(text)) + " px in " +
                    std::to_string(room.width()) + " × " + std::to_string(room.height()) + ")");
    }
  }
  EXPECT_GT(checked, 20);
  std::string list;
  for (const std::string& c : cut) list += "\n  " + c;
  EXPECT_TRUE(cut.empty()) << "cut labels:" << list;
}

INSTANTIATE_TEST_SUITE_P(OperatorScreens, ReadAtAGlance, testing::operatorScreens(),
                         testing::operatorScreenName);

}  // namespace
}  // namespace nacelle::ui
