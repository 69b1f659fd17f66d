// SPDX-License-Identifier: GPL-3.0-or-later
// The console's telemetry model: what every plot, panel and view draws from. Against a real
// nacelle-rt: each sample read once and in order, a hole marked where a stalled GUI thread lost
// samples. And the live comparison's window, which the model keeps for the comparison panel.
#include <gtest/gtest.h>

#include <QApplication>
#include <QTemporaryDir>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "connection/rt_connection.hpp"
#include "integration/rt_process.hpp"
#include "model/strategy_window.hpp"
#include "model/telemetry_model.hpp"
#include "plots/live_plot.hpp"
#include "plots/telemetry_plots.hpp"
#include "support/qt_wait.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;

/// A sample of `force` per strategy (k + 1 times it for strategy k) at `time` in `state`.
void add(StrategyWindow& w, double time, double force, std::uint32_t state,
         std::uint32_t applied = 1) {
  telemetry::ArchiRecord r;
  r.strategy = applied;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i) r.strategy_forces[k][i] = (k + 1) * force * (i == 2 ? -1.0 : 0.5);
  w.add(state, time, r);
}

constexpr auto kEnabled = static_cast<std::uint32_t>(link::MachineState::kEnabled);
constexpr auto kMoving = static_cast<std::uint32_t>(link::MachineState::kMoving);

TEST(StrategyWindow, OverThePlotWindowItKeepsTheSpanAndGivesPeakAndRmsPerStrategy) {
  StrategyWindow w;
  EXPECT_TRUE(w.empty());
  w.setSpan(1.0);
  add(w, 0.0, 100.0, kEnabled);  // leaves the window 1.5 s later
  for (int n = 1; n <= 4; ++n) add(w, 0.5 * n, 10.0, kEnabled, 2);
  const StrategyWindow::Figures f = w.figures();
  // Kept: t = 1.0, 1.5, 2.0 (t = 0.5 is exactly 1.5 s before the newest: out).
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(f.peak[k], (k + 1) * 10.0) << "the 100 N sample left with its time";
    EXPECT_DOUBLE_EQ(f.per_drive[k][2], (k + 1) * 10.0);
    EXPECT_DOUBLE_EQ(f.per_drive[k][0], (k + 1) * 5.0);
    // RMS over drives and samples: sqrt(Σ‖F‖² / (4 n)), ‖F‖² = 1.75 ((k + 1) 10 N)².
    EXPECT_DOUBLE_EQ(f.rms[k], (k + 1) * 10.0 * std::sqrt(1.75) / 2.0);
  }
  EXPECT_EQ(w.applied(), 2u);
}

TEST(StrategyWindow, OverTheCurrentMoveItStartsAfreshAndKeepsTheLastMoveOnceStopped) {
  StrategyWindow w;
  w.setSpan(0.1);  // shorter than the move: not what bounds it
  w.setOverCurrentMove(true);
  add(w, 0.0, 500.0, kEnabled);  // before the move: forgotten when it starts
  add(w, 1.0, 20.0, kMoving);
  add(w, 1.5, 40.0, kMoving);
  add(w, 2.0, 30.0, kMoving);
  add(w, 2.5, 900.0, kEnabled);  // after it: not the move's
  EXPECT_DOUBLE_EQ(w.figures().peak[0], 40.0);
  add(w, 3.0, 5.0, kMoving);  // the next move
  EXPECT_DOUBLE_EQ(w.figures().peak[0], 5.0);
  w.setOverCurrentMove(false);
  EXPECT_TRUE(w.empty()) << "a new span starts afresh";
}

/// A nacelle-rt at 10 kHz: its 8192-sample ring holds 0.8 s, so a stall outruns it quickly.
class TelemetryModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rt_ = std::make_unique<nacelle::testing::RtProcess>(
        nacelle::testing::uniqueName("telemetry-model"),
        std::vector<std::string>{"--rate", "10000"});
    ASSERT_TRUE(rt_->ready()) << rt_->log();
    RtConnection::Options options;
    options.name = QString::fromStdString(rt_->name());
    options.attach_only = true;
    connection_ = std::make_unique<RtConnection>(options);
    model_ = std::make_unique<TelemetryModel>(*connection_);
    QObject::connect(model_.get(), &TelemetryModel::frameReady, [this] { ++frames_; });
    connection_->start();
    ASSERT_TRUE(waitFor([&] { return connection_->connected(); }, 3s));
  }

  std::unique_ptr<nacelle::testing::RtProcess> rt_;
  std::unique_ptr<RtConnection> connection_;
  std::unique_ptr<TelemetryModel> model_;
  int frames_ = 0;
};

TEST_F(TelemetryModelTest, EachSampleOnceInOrderAndTheHoleAStalledGuiLeavesIsMarked) {
  std::uint64_t previous = 0, read = 0;
  int nonempty = 0;
  for (int frame = 0; frame < 15; ++frame) {
    waitFor([] { return false; }, 33ms);  // a frame's worth of samples, events served
    model_->drain();
    const auto& batch = model_->batch();
    if (!batch.empty()) ++nonempty;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (previous != 0) {
        EXPECT_EQ(batch[i].cycle, previous + 1) << "frame " << frame;
      }
      EXPECT_FALSE(model_->gapBefore(i));
      previous = batch[i].cycle;
    }
    read += batch.size();
  }
  ASSERT_GT(read, 3000u) << "15 frames at 10 kHz";
  EXPECT_EQ(model_->shown(), read);
  EXPECT_EQ(model_->missed(), 0u);
  EXPECT_EQ(model_->last().cycle, previous);
  EXPECT_EQ(frames_, nonempty) << "one frameReady per drain that read something";

  std::this_thread::sleep_for(1200ms);  // the GUI thread busy past what the ring holds
  model_->drain();
  const auto& batch = model_->batch();
  ASSERT_FALSE(batch.empty());
  EXPECT_GT(model_->missed(), 0u);
  EXPECT_TRUE(model_->gapBefore(0)) << "no line may be drawn across the lost samples";
  EXPECT_EQ(batch[0].cycle, previous + 1 + model_->missed());
  for (std::size_t i = 1; i < batch.size(); ++i) EXPECT_FALSE(model_->gapBefore(i)) << i;
  EXPECT_EQ(model_->shown(), read + batch.size());
}

TEST_F(TelemetryModelTest, PlotsBindChannelsByNameAndSayWhichTheRobotHasNot) {
  LivePlot plot("drive position", "mm", {{"q1", Qt::red}, {"τ1", Qt::green}});
  TelemetryPlots plots(*model_, nullptr);
  plots.add(&plot, {{"q1", 1e3}, {"torque1"}});  // ARCHI has no torque1: DexTAR's
  for (int frame = 0; frame < 5; ++frame) {
    waitFor([] { return false; }, 33ms);
    model_->drain();
  }
  ASSERT_GT(model_->shown(), 0u);
  const int q1 = model_->channelIndex("q1");
  ASSERT_GE(q1, 0);
  EXPECT_EQ(model_->channels()[static_cast<std::size_t>(q1)].unit, "m");
  ASSERT_FALSE(plot.envelope(0).columns().empty());
  EXPECT_DOUBLE_EQ(plot.envelope(0).columns().back().last, 1e3 * model_->last().channels[q1])
      << "the channel named, in the plot's unit";
  EXPECT_EQ(plot.sampleCount(1), 0u) << "a line the robot has not is not drawn";
  EXPECT_EQ(plot.note().toStdString(), "nacelle-rt publishes no channel torque1");
}

TEST_F(TelemetryModelTest, AConsoleWhoseSlotWasTakenWhileItHungLetsGoOfTheSegmentAndComesBack) {
  QTemporaryDir folder;
  ASSERT_TRUE(folder.isValid());
  model_->recorder().start(folder.filePath("recording.csv").toStdString(), *connection_->client());
  std::optional<RecordingSummary> ended;
  QObject::connect(model_.get(), &TelemetryModel::recordingEnded,
                   [&](const RecordingSummary& s) { ended = s; });
  waitFor(
      [&] {
        model_->drain();
        return false;
      },
      100ms);
  const std::uint64_t before = model_->last().cycle;
  ASSERT_GT(before, 0u);

  // Every other slot is taken by a client that keeps beating; the console's GUI thread hangs
  // past the RT's reclaim time (its heartbeats stop with its event loop), and a newcomer takes
  // its slot, whose segment mapping the console lets go of when it finds out.
  std::vector<std::unique_ptr<link::LinkClient>> others;
  for (std::uint32_t i = 1; i < link::kClientSlots; ++i)
    others.push_back(std::make_unique<link::LinkClient>(rt_->name()));
  std::atomic<bool> done{false};
  std::thread beat([&] {
    while (!done.load()) {
      for (auto& c : others) c->heartbeat();
      std::this_thread::sleep_for(20ms);
    }
  });
  std::this_thread::sleep_for(5300ms);
  auto newcomer = std::make_unique<link::LinkClient>(rt_->name());
  // The GUI thread runs again: frames drain as they would, with the connection gone from
  // under them (unmapped memory before the fix: a crash).
  EXPECT_TRUE(waitFor(
      [&] {
        model_->drain();
        return !connection_->connected();
      },
      2s));
  for (int frame = 0; frame < 5; ++frame) {
    waitFor([] { return false; }, 33ms);
    model_->drain();
  }
  ASSERT_TRUE(ended.has_value()) << "the recording stopped while its segment was mapped";
  EXPECT_GT(ended->samples, 1000u);
  EXPECT_FALSE(model_->recorder().recording());

  // A slot comes free: the console attaches again to the same nacelle-rt, and the samples it
  // could not read are a hole, not a line drawn across.
  newcomer.reset();
  done = true;
  beat.join();
  others.clear();
  ASSERT_TRUE(waitFor([&] { return connection_->connected(); }, 3s));
  std::size_t read = 0;
  ASSERT_TRUE(waitFor(
      [&] {
        model_->drain();
        read = model_->batch().size();
        return read > 0;
      },
      2s));
  EXPECT_GT(model_->batch()[0].cycle, before + 10000) << "5 s at 10 kHz went by";
  EXPECT_TRUE(model_->gapBefore(0));
}

TEST_F(TelemetryModelTest, ANewNacelleRtStartsTheSampleAndMissedTotalsAgain) {
  waitFor(
      [&] {
        model_->drain();
        return false;
      },
      200ms);
  std::this_thread::sleep_for(1200ms);  // past what the ring holds: samples missed
  model_->drain();
  ASSERT_GT(model_->shown(), 1000u);
  ASSERT_GT(model_->missed(), 0u);
  // A Restart: this nacelle-rt ends, a new one comes under the same name.
  const std::string name = rt_->name();
  rt_.reset();
  ASSERT_TRUE(waitFor([&] { return !connection_->connected(); }, 3s));
  rt_ = std::make_unique<nacelle::testing::RtProcess>(name,
                                                      std::vector<std::string>{"--rate", "10000"});
  ASSERT_TRUE(rt_->ready()) << rt_->log();
  ASSERT_TRUE(waitFor([&] { return connection_->connected(); }, 5s));
  std::uint64_t read = 0;
  for (int frame = 0; frame < 5; ++frame) {
    waitFor([] { return false; }, 33ms);
    model_->drain();
    read += model_->batch().size();
  }
  ASSERT_GT(read, 0u);
  EXPECT_EQ(model_->shown(), read) << "the status bar's total carried over the Restart";
  EXPECT_EQ(model_->missed(), 0u) << "the old nacelle-rt's missed samples carried over";
}

}  // namespace
}  // namespace nacelle::ui
