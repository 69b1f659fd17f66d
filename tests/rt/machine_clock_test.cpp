// SPDX-License-Identifier: GPL-3.0-or-later
// How the machine's motions advance: one period a cycle on the cycles' clock (a simulated
// robot), by the wall-clock time since the last cycle on the wall clock (a real robot, in HAL):
// a loop that runs late finishes a move on time by the wall clock, and HAL's catch-up calls,
// which come with no time between them, do not advance it at all.
#include <gtest/gtest.h>

#include <cmath>

#include "link/link_client.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle {
namespace {

using link::CommandType;
using link::MachineState;
using testing::command;
using testing::moveTo;

/// Cycles until the move of `seconds` started now is done, the loop running every `gap` periods.
int cyclesToFinish(machine::MachineBase::Clock clock, int gap) {
  testing::MachineRig rig;
  rig.machine_.setClock(clock);
  rig.run(5);
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  EXPECT_EQ(rig.request(moveTo(0.955, -0.5, std::numbers::pi / 2, 1.0, 2)).status,
            link::ReplyStatus::kAccepted);
  for (int n = 1; n < 5000; ++n) {
    rig.segment_->clients[0].heartbeat_ns = rig.now_ns_;
    rig.machine_.cycle(rig.now_ns_, machine::CycleTiming{});
    rig.now_ns_ += gap * rig.period_ns();
    if (rig.machine_.state() == MachineState::kEnabled) return n;
    EXPECT_NE(rig.machine_.state(), MachineState::kFault) << rig.status().fault;
  }
  return -1;
}

TEST(MachineClock, OnTheCyclesClockAMoveTakesItsDurationInCycles) {
  const int period_cycles = 2000;  // 1 s at 2 kHz
  EXPECT_NEAR(cyclesToFinish(machine::MachineBase::Clock::kCycles, 1), period_cycles, 10);
  EXPECT_NEAR(cyclesToFinish(machine::MachineBase::Clock::kCycles, 2), period_cycles, 10)
      << "a loop running late delays the simulated world with it";
}

TEST(MachineClock, OnTheWallClockALateLoopFinishesTheMoveOnTime) {
  EXPECT_NEAR(cyclesToFinish(machine::MachineBase::Clock::kWallClock, 1), 2000, 10);
  EXPECT_NEAR(cyclesToFinish(machine::MachineBase::Clock::kWallClock, 2), 1000, 10)
      << "every cycle is two periods late: the robot does not wait";
}

TEST(MachineClock, CatchUpCallsWithNoTimeBetweenThemDoNotAdvanceTheMove) {
  testing::MachineRig rig;
  rig.machine_.setClock(machine::MachineBase::Clock::kWallClock);
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  ASSERT_EQ(rig.request(moveTo(0.955, -0.5, std::numbers::pi / 2, 1.0, 2)).status,
            link::ReplyStatus::kAccepted);
  rig.run(200);
  link::TelemetryReader samples(rig.segment_->telemetry, true);
  for (int n = 0; n < 50; ++n) {  // HAL's catch-up: the same instant, again and again
    rig.segment_->clients[0].heartbeat_ns = rig.now_ns_;
    rig.machine_.cycle(rig.now_ns_, machine::CycleTiming{});
  }
  link::TelemetrySample sample;
  telemetry::ArchiRecord s, first{};
  int count = 0;
  while (samples.next(sample)) {
    s = rig.record(sample);
    if (count++ == 0) first = s;
    EXPECT_EQ(s.x_desired[0], first.x_desired[0]) << "the setpoint stood still";
    for (double v : s.x_dot_desired) EXPECT_TRUE(std::isfinite(v));
    for (double a : s.x_ddot) EXPECT_TRUE(std::isfinite(a));
  }
  EXPECT_EQ(count, 50);
  EXPECT_GT(first.x_dot_desired[0], 0.0) << "mid-move, at speed";
  EXPECT_EQ(rig.machine_.state(), MachineState::kMoving);
}

}  // namespace
}  // namespace nacelle
