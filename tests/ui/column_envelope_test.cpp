// SPDX-License-Identifier: GPL-3.0-or-later
// The live plots' data model: per pixel column the same min and max as the raw samples, kept
// incrementally, trimmed to the window; and a plot that draws O(columns) points, nothing while
// hidden, and nothing again when nothing changed.
#include <gtest/gtest.h>

#include <QApplication>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "model/column_envelope.hpp"
#include "plots/live_plot.hpp"

#include <qcustomplot.h>

namespace nacelle::ui {
namespace {

struct Extremes {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  std::uint32_t samples = 0;
};

TEST(ColumnEnvelope, EveryColumnHasTheRawMinAndMax) {
  const double width = 0.005;  // 10 s over 2000 columns
  ColumnEnvelope envelope(width);
  std::map<std::int64_t, Extremes> raw;
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_int_distribution<int> gap(0, 500);
  for (int n = 0; n < 40000; ++n) {  // 20 s at 2 kHz, with spikes and missed samples
    const double t = n / 2000.0;
    if (gap(random) == 0) {
      envelope.appendGap();
      continue;
    }
    double v = std::sin(3.0 * t) + noise(random);
    if (n % 997 == 0) v += 50.0;  // a one-sample spike must survive decimation
    envelope.append(t, v);
    Extremes& e = raw[static_cast<std::int64_t>(std::floor(t / width))];
    e.min = std::min(e.min, v);
    e.max = std::max(e.max, v);
    ++e.samples;
  }
  // A gap can split a column in two entries: merge them back by index.
  std::map<std::int64_t, Extremes> kept;
  std::uint64_t samples = 0;
  for (const ColumnEnvelope::Column& c : envelope.columns()) {
    Extremes& e = kept[c.index];
    e.min = std::min(e.min, c.min);
    e.max = std::max(e.max, c.max);
    e.samples += c.samples;
    samples += c.samples;
    EXPECT_LE(c.min, c.first);
    EXPECT_GE(c.max, c.last);
  }
  ASSERT_EQ(kept.size(), raw.size());
  for (const auto& [index, e] : raw) {
    ASSERT_TRUE(kept.count(index)) << index;
    EXPECT_EQ(kept[index].min, e.min) << "column " << index;
    EXPECT_EQ(kept[index].max, e.max) << "column " << index;
    EXPECT_EQ(kept[index].samples, e.samples) << "column " << index;
  }
  EXPECT_EQ(samples, envelope.samples());

  // Trimmed to the last 10 s: only whole columns before it go.
  envelope.trimBefore(10.0);
  for (const ColumnEnvelope::Column& c : envelope.columns())
    EXPECT_GT(static_cast<double>(c.index + 1) * width, 10.0);
  std::uint64_t after = 0;
  for (const auto& [index, e] : raw)
    if (static_cast<double>(index + 1) * width > 10.0) after += e.samples;
  EXPECT_EQ(envelope.samples(), after);
}

TEST(ColumnEnvelope, AGapBreaksTheLineAndNanIsAGap) {
  ColumnEnvelope envelope(0.01);
  envelope.append(0.000, 1.0);
  envelope.append(0.001, 2.0);
  envelope.appendGap();
  envelope.append(0.002, 3.0);
  envelope.append(0.003, std::nan(""));
  envelope.append(0.004, 4.0);
  ASSERT_EQ(envelope.columns().size(), 3u);
  EXPECT_FALSE(envelope.columns()[0].gap_before);
  EXPECT_TRUE(envelope.columns()[1].gap_before);
  EXPECT_TRUE(envelope.columns()[2].gap_before);
  EXPECT_EQ(envelope.samples(), 4u);
}

TEST(LivePlotDecimation, AFullWindowDrawsAtMostTwoPointsPerColumnAndNothingWhenHidden) {
  LivePlot plot("load", "-", {{"a", Qt::red}, {"b", Qt::green}});
  plot.resize(800, 300);
  plot.show();
  double values[2];
  for (int n = 0; n < 20000; ++n) {  // 10 s at 2 kHz
    const double t = n / 2000.0;
    values[0] = std::sin(t);
    values[1] = n == 12345 ? 99.0 : std::cos(t);
    plot.append(t, values);
  }
  plot.endBatch();
  EXPECT_EQ(plot.sampleCount(0), 20000u);
  const int pixels = plot.plot()->axisRect()->width();
  EXPECT_LE(plot.pointCount(0), 2 * pixels + 2) << "two points per pixel column";
  EXPECT_GT(plot.pointCount(0), pixels) << "and no fewer";
  EXPECT_EQ(plot.plot()->yAxis->range().upper > 99.0, true) << "the spike is drawn";
  const std::uint64_t redraws = plot.redraws();
  plot.endBatch();
  EXPECT_EQ(plot.redraws(), redraws) << "nothing changed: not redrawn";
  plot.hide();
  values[0] = values[1] = 0.0;
  plot.append(10.0, values);
  plot.endBatch();
  EXPECT_EQ(plot.redraws(), redraws) << "hidden: not drawn";
  plot.show();
  plot.endBatch();
  EXPECT_EQ(plot.redraws(), redraws + 1) << "shown again: drawn";
}

TEST(LivePlotPause, APausedPlotKeepsItsDataAndZoomsIntoThem) {
  LivePlot plot("load", "-", {{"a", Qt::red}});
  plot.resize(800, 300);
  plot.show();
  double v = 0.0;
  int n = 0;
  const auto feed = [&](double seconds) {
    for (const int end = n + static_cast<int>(seconds * 2000); n < end; ++n) {
      const double t = n / 2000.0;
      v = n == 18000 ? 42.0 : std::sin(t);  // a spike at t = 9 s
      plot.append(t, &v);
    }
    plot.endBatch();
  };
  feed(10.0);
  plot.setPaused(true);
  feed(15.0);  // more than a window of new samples while paused
  EXPECT_GE(plot.sampleCount(0), 20000u) << "the paused window's samples are all kept";
  // Zoom into [-1.5, -0.5] s before the pause: the spike at -1 s is there, finely drawn.
  plot.plot()->xAxis->setRange(-1.5, -0.5);
  const int points = plot.pointCount(0);
  EXPECT_GT(points, 400) << "drawn at the zoom's resolution, not the whole window's";
  double peak = 0.0;
  for (auto it = plot.plot()->graph(0)->data()->constBegin();
       it != plot.plot()->graph(0)->data()->constEnd(); ++it)
    peak = std::max(peak, it->value);
  EXPECT_EQ(peak, 42.0);
  plot.setPaused(false);
  feed(0.1);
  EXPECT_LE(plot.sampleCount(0), 20000u + 20u) << "live again: one window (and a column)";
  EXPECT_NEAR(plot.plot()->xAxis->range().lower, -10.0, 1e-9);
}

}  // namespace
}  // namespace nacelle::ui
