// SPDX-License-Identifier: GPL-3.0-or-later
// The live plots as an operator reads them: one time axis down a stack, the legend above the
// data (never over it) and a hidden channel that reads as off, a double-click that fits the
// data shown, value ticks that fit a small plot, and a picture that costs nothing while it
// does not change (counted in replots, not timed).
#include <gtest/gtest.h>

#include <QApplication>
#include <QLabel>
#include <QSplitter>
#include <QTest>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "plots/live_plot.hpp"
#include "support/qt_wait.hpp"

#include <qcustomplot.h>

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;

/// Feeds `seconds` of 2 kHz samples from `value(t, channel)` after `t0`, in 33 ms frames; the
/// queued replots run after each.
template <class Value>
double feed(std::vector<LivePlot*> plots, double t0, double seconds, Value value) {
  const int per_frame = 66;
  const int frames = static_cast<int>(seconds * 2000) / per_frame;
  double t = t0;
  for (int f = 0; f < frames; ++f) {
    for (int n = 0; n < per_frame; ++n, t += 0.0005) {
      double v[4];
      for (int c = 0; c < 4; ++c) v[c] = value(t, c);
      for (LivePlot* p : plots) p->append(t, v);
    }
    for (LivePlot* p : plots) p->endBatch();
    QApplication::processEvents();  // the queued replots, as the console's event loop runs them
  }
  return t;
}

TEST(LivePlotStack, EveryPlotsTimeAxisStartsAndEndsAtTheSameX) {
  QSplitter stack(Qt::Vertical);
  // Tick labels of very different widths: "0.0001" and "20000".
  auto* small = new LivePlot("small", "m", {{"a", Qt::red}});
  auto* large = new LivePlot("large", "N", "rad", {{"b", Qt::green}, {"c", Qt::blue, true}});
  auto* plain = new LivePlot("plain", "s", {{"d", Qt::yellow}});
  const std::vector<LivePlot*> plots{small, large, plain};
  for (LivePlot* p : plots) stack.addWidget(p);
  LivePlot::alignTimeAxes(plots);
  stack.resize(700, 600);
  stack.show();
  feed(plots, 0.0, 3.0,
       [](double t, int c) { return c == 0 ? 1e-4 * std::sin(t) : 2e4 * std::sin(t + c); });
  // The margins settle within a few layouts: each plot lays out again when another's grow.
  for (int i = 0; i < 5; ++i) {
    for (LivePlot* p : plots) p->plot()->replot(QCustomPlot::rpImmediateRefresh);
    QApplication::processEvents();
  }
  const QRect first = small->plot()->axisRect()->rect();
  for (LivePlot* p : plots) {
    EXPECT_EQ(p->plot()->axisRect()->rect().left(), first.left());
    EXPECT_EQ(p->plot()->axisRect()->rect().right(), first.right());
  }
  // Paused at one time, the cursor stands at one x in every plot.
  for (LivePlot* p : plots) {
    p->setPaused(true);
    p->setCursorTime(-1.0);
  }
  const double x = small->plot()->xAxis->coordToPixel(-1.0);
  for (LivePlot* p : plots) EXPECT_DOUBLE_EQ(p->plot()->xAxis->coordToPixel(-1.0), x);
}

TEST(LivePlotLegend, TheLegendAndBadgeSitAboveTheDataAndAHiddenChannelReadsAsOff) {
  LivePlot plot("drive force", "N", "deg",
                {{"F1", Qt::red}, {"F2", Qt::green}, {"θ", Qt::blue, true}});
  plot.resize(620, 140);
  plot.show();
  feed({&plot}, 0.0, 2.0, [](double t, int c) { return 100.0 * std::sin(3 * t + c); });
  plot.plot()->replot(QCustomPlot::rpImmediateRefresh);
  QCustomPlot* qcp = plot.plot();
  const QRect data = qcp->axisRect()->rect();
  EXPECT_LE(qcp->legend->outerRect().bottom(), data.top()) << "the legend row is above the data";
  plot.setPaused(true);
  plot.setNote("a note about the curves");
  qcp->replot(QCustomPlot::rpImmediateRefresh);
  for (const char* name : {"pausedBadge", "plotNote"}) {
    const auto* label = qcp->findChild<QLabel*>(name);
    ASSERT_NE(label, nullptr);
    EXPECT_FALSE(label->geometry().intersects(data)) << name << " covers the data";
    EXPECT_LE(label->geometry().right(), data.right()) << name << " covers the right axis";
  }
  plot.setPaused(false);
  // A click on F2's entry hides it: the entry stays, struck through and dimmed, no box.
  QCPPlottableLegendItem* entry = qcp->legend->itemWithPlottable(qcp->graph(1));
  ASSERT_NE(entry, nullptr);
  const QColor on = entry->textColor();
  QTest::mouseClick(qcp, Qt::LeftButton, Qt::NoModifier, entry->rect().center());
  EXPECT_FALSE(plot.channelVisible(1));
  EXPECT_TRUE(entry->font().strikeOut());
  EXPECT_LT(entry->textColor().lightness(), on.lightness());
  EXPECT_FALSE(entry->selected()) << "no selection box left";
  QTest::mouseClick(qcp, Qt::LeftButton, Qt::NoModifier, entry->rect().center());
  EXPECT_TRUE(plot.channelVisible(1));
  EXPECT_FALSE(entry->font().strikeOut());
  EXPECT_EQ(entry->textColor(), on);
}

TEST(LivePlotPause, ADoubleClickFitsTheValueAxisToTheDataShown) {
  LivePlot plot("drive force", "N", {{"F1", Qt::red}});
  plot.setMinimumSpan(20.0);
  plot.resize(620, 200);
  plot.show();
  feed({&plot}, 0.0, 10.0, [](double t, int) { return 100.0 * std::sin(t); });
  plot.setPaused(true);
  QCustomPlot* qcp = plot.plot();
  qcp->yAxis->setRange(-3.0, 3.0);  // zoomed in, as the wheel does
  qcp->xAxis->setRange(-4.0, -2.0);
  QTest::mouseDClick(qcp, Qt::LeftButton, Qt::NoModifier, qcp->axisRect()->rect().center());
  const QCPRange y = qcp->yAxis->range();
  EXPECT_LE(y.lower, -99.0);
  EXPECT_GE(y.upper, 99.0);
  EXPECT_LT(y.size(), 260.0) << "fitted to ±100 N, not far beyond";
  EXPECT_DOUBLE_EQ(qcp->xAxis->range().lower, -10.0) << "the whole window again";
}

TEST(LivePlotTicks, ValueTicksFitTheHeightOfASmallPlot) {
  LivePlot plot("acceleration", "m/s²", "rad/s²", {{"ẍ", Qt::red}, {"θ̈", Qt::blue, true}});
  plot.resize(620, 100);
  plot.show();
  feed({&plot}, 0.0, 2.0, [](double t, int c) { return (c == 0 ? 3.0 : 47.0) * std::sin(5 * t); });
  for (int i = 0; i < 3; ++i) {
    plot.plot()->replot(QCustomPlot::rpImmediateRefresh);
    QApplication::processEvents();
  }
  for (QCPAxis* axis : {plot.plot()->yAxis, plot.plot()->yAxis2}) {
    const QVector<double> ticks = axis->tickVector();
    const int line = QFontMetrics(axis->tickLabelFont()).height();
    for (int i = 1; i < ticks.size(); ++i)
      EXPECT_GE(std::abs(axis->coordToPixel(ticks[i]) - axis->coordToPixel(ticks[i - 1])), line)
          << "labels " << ticks[i - 1] << " and " << ticks[i] << " overlap";
  }
}

/// The ticks of `axis` inside its range, and whether any two labels overlap or an end label
/// leaves the axis rect.
struct TickCheck {
  int inside = 0;
  bool overlap = false, outside_rect = false;
};
TickCheck checkTicks(QCPAxis* axis) {
  TickCheck c;
  const int line = QFontMetrics(axis->tickLabelFont()).height();
  const QRect rect = axis->axisRect()->rect();
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (const double tick : axis->tickVector()) {
    if (!axis->range().contains(tick)) continue;
    ++c.inside;
    const double y = axis->coordToPixel(tick);
    if (std::abs(y - previous) < line) c.overlap = true;
    if (y - 0.5 * line < rect.top() - 1 || y + 0.5 * line > rect.bottom() + 2)
      c.outside_rect = true;
    previous = y;
  }
  return c;
}

TEST(LivePlotTicks, EveryValueAxisShowsThreeLabelledTicksAtEveryHeightAndScale) {
  // The heights the console gives its plots at 1366 × 768 and at 1920 × 1080 at 150 % (the
  // smallest is LivePlot's minimum, five of them in a column), and signals from rest (the
  // minimum span alone) to moves of every size: 0.0123 mm of tracking error, 0.7 m/s, 180 N.
  for (const int height : {90, 100, 115, 140, 180, 260}) {
    for (const double amplitude : {0.0, 0.0123, 0.07, 0.7, 3.3, 47.0, 180.0, 2600.0}) {
      LivePlot plot("tracking error", "mm", "deg", {{"x", Qt::red}, {"θ", Qt::blue, true}});
      plot.setMinimumSpan(0.05, 0.05);
      plot.resize(620, height);
      plot.show();
      feed({&plot}, 0.0, 1.0, [&](double t, int c) {
        return (c == 0 ? amplitude : 0.3 * amplitude) * std::sin(5 * t) + 0.1 * amplitude;
      });
      for (int i = 0; i < 3; ++i) {
        plot.plot()->replot(QCustomPlot::rpImmediateRefresh);
        QApplication::processEvents();
      }
      for (QCPAxis* axis : {plot.plot()->yAxis, plot.plot()->yAxis2}) {
        const TickCheck c = checkTicks(axis);
        const std::string where = "plot " + std::to_string(height) + " px high (axis rect " +
                                  std::to_string(axis->axisRect()->height()) + " px), ±" +
                                  std::to_string(amplitude) + ", range " +
                                  std::to_string(axis->range().lower) + " to " +
                                  std::to_string(axis->range().upper);
        EXPECT_GE(c.inside, 3) << where;
        EXPECT_FALSE(c.overlap) << where;
        // From 45 px up (most of the console's plots) the end labels stay inside the rect;
        // below, they may reach half a line past it rather than overlap.
        if (axis->axisRect()->height() >= 45) {
          EXPECT_FALSE(c.outside_rect) << where << ": an end label leaves the axis rect";
        }
      }
    }
  }
}

TEST(LivePlotCost, AnUnchangedPictureIsNotReplottedAndARestingPlotDrawsAtItsRestRate) {
  LivePlot plot("velocity", "m/s", {{"ẋ", Qt::red}, {"ẏ", Qt::green}});
  plot.setMinimumSpan(0.01);
  plot.resize(620, 150);
  plot.show();
  // A full window of a robot at rest: zeros.
  double t = feed({&plot}, 0.0, 10.5, [](double, int) { return 0.0; });
  const std::uint64_t replots = plot.replots();
  t = feed({&plot}, t, 2.0, [](double, int) { return 0.0; });
  EXPECT_EQ(plot.replots(), replots) << "the flat line scrolls into the same pixels";
  t = feed({&plot}, t, 0.1, [](double, int c) { return c == 0 ? 0.004 : 0.0; });
  EXPECT_GT(plot.replots(), replots) << "a change is drawn at once";
  // At rest, noise that moves pixels is drawn once in kRestFrames frames.
  plot.setResting(true);
  std::mt19937 random(1);
  std::normal_distribution<double> noise(0.0, 0.002);
  const std::uint64_t before = plot.replots();
  const int frames = 60;
  feed({&plot}, t, frames * 0.033, [&](double, int) { return noise(random); });
  EXPECT_LE(plot.replots() - before,
            static_cast<std::uint64_t>(frames / LivePlot::kRestFrames + 1));
}

}  // namespace
}  // namespace nacelle::ui
