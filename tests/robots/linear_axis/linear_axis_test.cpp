// SPDX-License-Identifier: GPL-3.0-or-later
// The third robot proves that a robot is a module: the linear axis, written in this folder
// alone and registered by one line, runs in the RT host, nacelle-ctl moves it and the console
// plots its channels by name, none of them knowing it.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDoubleSpinBox>
#include <QSlider>
#include <algorithm>
#include <chrono>

#include "connection/rt_connection.hpp"
#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"
#include "panels/jog_panel.hpp"
#include "panels/move_panel.hpp"
#include "panels/settings_panel.hpp"
#include "panels/value_field.hpp"
#include "plots/live_plot.hpp"
#include "support/qt_wait.hpp"
#include "window/main_window.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using testing::ctl;

/// The console's plot holding a line of that name; null if none.
LivePlot* plotWith(const MainWindow& window, const QString& line, int& index) {
  for (LivePlot* p : window.plots())
    for (int i = 0; i < p->channelCount(); ++i)
      if (p->channelName(i) == line) {
        index = i;
        return p;
      }
  return nullptr;
}

TEST(ThirdRobot, ALinearAxisModuleRunsInTheRtHostMovesByNacelleCtlAndIsPlottedByName) {
  testing::RtProcess rt(testing::uniqueName("linear-axis"),
                        {"--robot", "linear-axis", "--config", NACELLE_LINEAR_AXIS_CONFIG},
                        NACELLE_LINEAR_AXIS_RT_PATH);
  ASSERT_TRUE(rt.ready()) << rt.log();
  const link::LinkMonitor monitor(rt.name());
  EXPECT_EQ(monitor.robotName(), "linear-axis");

  RtConnection::Options options;
  options.name = QString::fromStdString(rt.name());
  options.robot = "linear-axis";
  options.attach_only = true;
  RtConnection connection(options);
  connection.start();
  ASSERT_TRUE(waitFor([&] { return connection.connected(); }, 3s));
  MainWindow window(connection, "linear-axis");
  window.show();

  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  ASSERT_EQ(ctl({"--name", rt.name(), "move", "--pose", "0.1,0", "--duration", "1"}, &err), 0)
      << err << rt.log();
  EXPECT_NEAR(monitor.status().pose[0], 0.1, 1e-3) << "where nacelle-ctl sent it";
  EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "0.5,0", "--duration", "1"}, &err), 1)
      << "beyond its stroke: refused by its own machine";
  EXPECT_NE(err.find("outside the stroke"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "identify", "--out", ::testing::TempDir() + rt.name()}, &err),
            1);
  EXPECT_NE(err.find("runs linear-axis, which has no dynamic model"), std::string::npos) << err;
  ASSERT_EQ(ctl({"--name", rt.name(), "--json", "status"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("\"robot\":\"linear-axis\""), std::string::npos) << out;

  // The samples of the move are still in the ring (8 s at 1 kHz): the console draws them.
  waitFor([] { return false; }, 400ms);
  int position = -1, force = -1;
  const LivePlot* metres = plotWith(window, "position", position);
  const LivePlot* newtons = plotWith(window, "force", force);
  ASSERT_NE(metres, nullptr) << "a plot of the channels in m, one line named position";
  ASSERT_NE(newtons, nullptr);
  EXPECT_NE(metres, newtons) << "one plot per unit";
  int desired = -1;
  EXPECT_EQ(plotWith(window, "desired_position", desired), metres);
  EXPECT_GT(metres->sampleCount(position), 1000u);
  double top = -1.0;
  for (const ColumnEnvelope::Column& c : metres->envelope(position).columns())
    top = std::max(top, c.max);
  EXPECT_NEAR(top, 0.1, 2e-3) << "the carriage's position, as the channel says it";
  double push = 0.0;
  for (const ColumnEnvelope::Column& c : newtons->envelope(force).columns())
    push = std::max(push, c.max);
  EXPECT_GT(push, 0.5) << "it took force to move the carriage";
  EXPECT_TRUE(metres->note().isEmpty()) << metres->note().toStdString();

  // Its setting, declared in its channel table only: set by name through nacelle-ctl, which
  // knows nothing of it, and through the console's settings panel, built from that table.
  ASSERT_EQ(ctl({"--name", rt.name(), "set", "force_limit=2"}, &err), 0) << err;
  EXPECT_EQ(monitor.latestValue("force_limit"), 2.0);
  EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "0,0", "--duration", "1"}, &err), 1)
      << "the move back needs more than 80 % of 2 N";
  EXPECT_NE(err.find("beyond 80 % of 2 N"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "set", "force_limit=500"}, &err), 1);
  EXPECT_NE(err.find("force_limit 500.0 N: expected (0, 60] N"), std::string::npos) << err;
  SettingsPanel* settings = window.robotPanel<SettingsPanel>();
  ASSERT_NE(settings, nullptr);
  QDoubleSpinBox* limit = settings->field("force_limit");
  ASSERT_NE(limit, nullptr) << "a field for the channel of kind setting";
  EXPECT_TRUE(waitFor([&] { return limit->value() == 2.0; }, 2s)) << "what the robot says";
  EXPECT_EQ(limit->suffix(), " N");
  limit->setValue(40.0);
  settings->apply();
  EXPECT_TRUE(waitFor([&] { return monitor.latestValue("force_limit") == 40.0; }, 2s))
      << settings->message().toStdString();
  EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "0,0", "--duration", "1"}, &err), 0) << err;

  // Its jog axis, declared in its channel table only (kind jog speed, "jog_x"): the console's
  // jog panel has x and no other axis, its full slider the speed nacelle-rt declares now; a
  // held jog moves the carriage towards +x and its release stops it.
  auto* jog = window.findChild<JogPanel*>();
  ASSERT_NE(jog, nullptr) << "a jog panel built from the channel table";
  ASSERT_NE(jog->button(0, +1), nullptr);
  for (int axis = 1; axis < link::kJogAxisCount; ++axis) {
    EXPECT_FALSE(jog->hasAxis(axis)) << axis;
    EXPECT_EQ(jog->button(axis, +1), nullptr) << axis;
  }
  EXPECT_EQ(monitor.latestValue("jog_x"), 0.5) << "the config's max_speed";
  EXPECT_TRUE(waitFor([&] { return jog->topSpeed(0) == 0.5; }, 2s)) << jog->topSpeed(0);
  const double before = monitor.status().pose[0];
  jog->speedSlider()->setValue(25);
  jog->startJog(0, +1);
  waitFor([] { return false; }, 500ms);
  EXPECT_EQ(monitor.status().motion, link::MotionKind::kJog);
  jog->stopJog();
  EXPECT_TRUE(waitFor(
      [&] {
        const link::Status st = monitor.status();
        return st.state == link::MachineState::kEnabled && st.motion == link::MotionKind::kHold;
      },
      2s))
      << jog->reason().toStdString() << rt.log();
  EXPECT_GT(monitor.status().pose[0], before + 0.02) << "0.125 m/s for about half a second";
  EXPECT_TRUE(jog->reason().isEmpty()) << jog->reason().toStdString();

  // A move to a goal in the coordinates it jogs (x alone), from the console's Move panel; one
  // beyond its stroke refused by its own machine, saying so.
  MovePanel* move = window.robotPanel<MovePanel>();
  ASSERT_NE(move, nullptr);
  ASSERT_NE(move->goal(0), nullptr);
  EXPECT_EQ(move->goal(1), nullptr);
  EXPECT_EQ(move->goal(2), nullptr);
  move->goal(0)->setValue(-0.05);
  move->duration()->setValue(0.8);
  move->run();
  EXPECT_TRUE(waitFor([&] { return move->message() == "move: done"; }, 4s))
      << move->message().toStdString();
  EXPECT_NEAR(monitor.status().pose[0], -0.05, 1e-3);
  move->goal(0)->setValue(0.5);
  move->run();
  EXPECT_TRUE(waitFor([&] { return move->message().startsWith("refused: "); }, 2s));
  EXPECT_TRUE(move->message().contains("outside the stroke")) << move->message().toStdString();
  EXPECT_NEAR(monitor.status().pose[0], -0.05, 1e-3) << "a refused move moves nothing";
  window.closeWithoutAsking();
}

}  // namespace
}  // namespace nacelle::ui
