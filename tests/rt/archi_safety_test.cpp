// SPDX-License-Identifier: GPL-3.0-or-later
// The safety chain of nacelle-rt's ARCHI machine on virtual time: limits that stop a jog
// softly and never trap the robot, limit recovery, the dead-man that needs a fresh press, moves
// that are checked densely and start only for the client that still waits, gains that stay in
// a range and do not change under a moving robot.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "link/link_names.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle::machine {
namespace {

using link::CommandType;
using link::MachineState;
using link::RejectReason;
using link::ReplyStatus;
using testing::command;
using testing::jog;
using testing::MachineRig;
using testing::moveTo;

/// Holds a jog like an operator: a press, then a refresh every 50 ms, until the machine stops
/// moving by itself or `seconds` pass. Returns the last refresh's reply.
template <class Rig>
link::Reply holdJog(Rig& rig, int axis, double velocity, double seconds) {
  link::Reply r = rig.request(jog(axis, velocity, false));
  if (r.status != ReplyStatus::kAccepted) return r;
  const int refreshes = static_cast<int>(seconds / 0.05);
  for (int i = 0; i < refreshes && rig.machine_.state() == MachineState::kMoving; ++i) {
    rig.run(100);
    if (rig.machine_.state() != MachineState::kMoving) break;
    r = rig.request(jog(axis, velocity, true));
  }
  rig.request(jog(axis, 0.0, true));
  rig.runUntil(MachineState::kEnabled, 2000);
  return r;
}

constexpr double kDrive4SoftMax = 2.15 - 2e-3;  // stroke_min 1.25 + 0.9, less the 2 mm margin

TEST(ArchiSafety, JogToTheEndOfAStrokeStopsSoftlyAndStaysEnabled) {
  MachineRig rig(archi::Pose(1.2, -0.6, 0.0));
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  holdJog(rig, 0, 0.05, 8.0);  // 0.25 m to the end of drive 4's stroke at 0.05 m/s
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  EXPECT_STREQ(rig.status().fault, "");
  const double q4 = rig.lastRecord().q[3];
  EXPECT_LE(q4, kDrive4SoftMax + 1e-4) << "stopped at the soft limit, not past it";
  EXPECT_GT(q4, kDrive4SoftMax - 0.01) << "and close to it: it jogged all the way";

  // Pressing again towards the limit moves it no further and does not fault.
  holdJog(rig, 0, 0.05, 1.0);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  EXPECT_LE(rig.lastRecord().q[3], kDrive4SoftMax + 1e-4);
  // Disable and enable work where it stopped: nothing traps it there.
  rig.request(command(CommandType::kDisable));
  rig.run(10);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.run(200);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  // And it jogs back.
  const double x = rig.status().pose[0];
  holdJog(rig, 0, -0.05, 0.5);
  EXPECT_LT(rig.status().pose[0], x - 0.01);
}

TEST(ArchiSafety, BeyondASoftLimitEnablesOnlyInRecoveryWithSlowJogsBackInside) {
  // q4 = x + 0.6987 at y = -0.6, θ = 0: x = 1.4503 puts drive 4 at 2.1490 m, 1 mm beyond its
  // soft limit and 1 mm inside the stroke.
  MachineRig rig(archi::Pose(1.4503, -0.6, 0.0));
  rig.run(5);
  const link::Reply normal = rig.request(command(CommandType::kEnable));
  ASSERT_EQ(normal.status, ReplyStatus::kRejected);
  EXPECT_EQ(normal.reason, RejectReason::kLimit);
  EXPECT_NE(std::string(normal.text).find("limit recovery"), std::string::npos) << normal.text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled);

  ASSERT_EQ(rig.request(command(CommandType::kEnableRecovery)).status, ReplyStatus::kAccepted);
  rig.run(100);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  EXPECT_EQ(rig.status().recovery, 1u);
  EXPECT_EQ(rig.request(moveTo(1.3, -0.6, 0.0, 2.0)).reason, RejectReason::kBadState)
      << "no moves in recovery";
  // Outwards: stopped at once, no further out, no fault.
  const double q4 = rig.lastRecord().q[3];
  // Only slow jogs: a faster one (the console's default speed) is clamped, and says so.
  const link::Reply fast = rig.request(jog(0, 0.1, false));
  EXPECT_EQ(fast.status, ReplyStatus::kAccepted) << fast.text;
  EXPECT_NE(std::string(fast.text).find("clamped to 0.020 m/s"), std::string::npos) << fast.text;
  rig.request(jog(0, 0.0, true));
  rig.run(400);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  holdJog(rig, 0, 0.02, 0.5);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  EXPECT_LT(rig.lastRecord().q[3], q4 + 2e-4);
  // Inwards: back inside, and recovery ends by itself.
  holdJog(rig, 0, -0.02, 0.5);
  rig.run(10);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  EXPECT_LT(rig.lastRecord().q[3], kDrive4SoftMax - 1e-3);
  EXPECT_EQ(rig.status().recovery, 0u);
  EXPECT_EQ(rig.request(moveTo(1.3, -0.6, 0.0, 2.0)).status, ReplyStatus::kAccepted);
}

TEST(ArchiSafety, ARefreshAfterTheDeadManExpiredDoesNotRestartTheJog) {
  MachineRig rig(archi::Pose(1.1, -0.55, 0.5));
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(jog(0, 0.1, false)).status, ReplyStatus::kAccepted);
  rig.run(100);
  ASSERT_EQ(rig.request(jog(0, 0.1, true)).status, ReplyStatus::kAccepted);
  // The client freezes: no refresh for 0.2 s, the dead-man ramps the jog down.
  rig.run(420);
  const link::Reply during = rig.request(jog(0, 0.1, true));
  EXPECT_EQ(during.status, ReplyStatus::kRejected) << "refused while it ramps down";
  EXPECT_NE(std::string(during.text).find("dead-man"), std::string::npos) << during.text;
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 1000));
  const double x = rig.status().pose[0];
  // Thawed, its next refresh arrives: refused, and the robot stays where it stopped.
  const link::Reply after = rig.request(jog(0, 0.1, true));
  EXPECT_EQ(after.status, ReplyStatus::kRejected);
  EXPECT_EQ(after.reason, RejectReason::kJogEnded)
      << "a refresh of an ended jog, told by its reason";
  rig.run(400);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  EXPECT_NEAR(rig.status().pose[0], x, 2e-4);
  // A fresh press starts a new jog.
  EXPECT_EQ(rig.request(jog(0, 0.1, false)).status, ReplyStatus::kAccepted);
  EXPECT_EQ(rig.machine_.state(), MachineState::kMoving);
}

// The kinematics repeat every turn: without a range, a θ jog wound the nacelle 11.8 turns and a
// move to θ = 90 (degrees typed as radians) was accepted.
TEST(ArchiSafety, ThetaHasARangeThatJogsMovesAndEnablingKeep) {
  MachineRig rig(archi::Pose(1.1, -0.55, 0.5));
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  const link::Reply far = rig.request(moveTo(1.0, -0.5, 90.0, 60.0));
  EXPECT_EQ(far.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(far.text).find("theta"), std::string::npos) << far.text;
  holdJog(rig, 2, 3.0, 25.0);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  const double theta = rig.status().pose[2];
  EXPECT_LE(theta, std::numbers::pi) << "stopped inside its range";
  // The look-ahead stops it where the jog's deceleration would end at the soft limit; the
  // controlled stop brakes harder, so it rests a little short of it.
  EXPECT_GT(theta, std::numbers::pi - 0.5) << "and near its end: it jogged all the way";
  holdJog(rig, 2, -3.0, 25.0);
  EXPECT_GE(rig.status().pose[2], -std::numbers::pi);
  EXPECT_LT(rig.status().pose[2], -std::numbers::pi + 0.5);
}

TEST(ArchiSafety, BeyondTheThetaRangeOnlyRecoveryEnablesAndItJogsBack) {
  config::ArchiConfig config = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  config.model.max_theta = 1.0;  // the robot rests at 1.2 rad
  testing::BasicMachineRig<config::ArchiConfig, drives::SimulatedArchiDrives, ArchiMachine,
                           MachineSettings, archi::Pose>
      rig(config, archi::Pose(1.1, -0.55, 1.2));
  const link::Reply r = rig.request(command(CommandType::kEnable));
  EXPECT_EQ(r.status, ReplyStatus::kRejected);
  EXPECT_EQ(r.reason, RejectReason::kLimit) << r.text;
  EXPECT_NE(std::string(r.text).find("theta"), std::string::npos) << r.text;
  ASSERT_EQ(rig.request(command(CommandType::kEnableRecovery)).status, ReplyStatus::kAccepted);
  holdJog(rig, 2, 0.1, 1.0);  // further out: refused by the recovery rule, nothing moves
  EXPECT_NEAR(rig.status().pose[2], 1.2, 1e-3);
  holdJog(rig, 2, -0.1, 3.5);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << rig.status().fault;
  EXPECT_LT(rig.status().pose[2], 1.0);
  rig.run(2);  // the next cycle sees it at rest inside
  EXPECT_EQ(rig.status().recovery, 0u) << "back inside: recovery ended";
}

TEST(ArchiSafety, AJogStepThatWouldTakeLongerThanAnyMoveIsRefused) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  link::Command step = command(CommandType::kJogStep);
  step.axis = 0;
  step.step = 0.01;
  step.velocity = 1e-300;
  const link::Reply r = rig.request(step);
  EXPECT_EQ(r.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(r.text).find("would take"), std::string::npos) << r.text;
}

TEST(ArchiSafety, ShortMovesAreRefusedWithTheLimitTheyBreak) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  // Shorter than two control periods (a denormal included) it is a jump, not a move: out of
  // range. Longer, it is refused for the drive speed it would need.
  for (const double duration : {5e-324, 1e-9, 1e-4, 5e-4, 0.002, 0.01}) {
    const link::Reply r = rig.request(moveTo(1.0, -0.52, 1.4, duration));
    EXPECT_EQ(r.status, ReplyStatus::kRejected) << duration << " s";
    const bool jump = duration < 0.001;
    EXPECT_EQ(r.reason, jump ? RejectReason::kOutOfRange : RejectReason::kLimit)
        << duration << " s: " << r.text;
    EXPECT_NE(std::string(r.text).find(jump ? "expected 0.001 to 600 s" : "limit"),
              std::string::npos)
        << r.text;
    rig.run(5);
    EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << "nothing moved";
  }
}

TEST(ArchiSafety, ALongMoveIsCheckedWithinASecond) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  const std::uint64_t id = rig.send(moveTo(1.1, -0.55, 1.0, 600.0));
  const auto r = rig.reply(id, 2000);  // 1 s of 2 kHz cycles
  ASSERT_TRUE(r) << "no verdict within a second";
  EXPECT_EQ(r->status, ReplyStatus::kAccepted) << r->text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kMoving);
}

TEST(ArchiSafety, AMoveWhoseClientLeftDuringItsCheckNeverStarts) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  rig.send(moveTo(1.1, -0.55, 1.0, 600.0));
  rig.run(10);  // being checked
  // The client gave up and exited; another process claims the slot (a new generation).
  link::ClientSlot& slot = rig.segment_->clients[MachineRig::kClient];
  slot.generation.fetch_add(1);
  rig.run(3000);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << "the move was not given to anyone";
  link::Reply stale;
  EXPECT_FALSE(slot.replies.pop(stale)) << "the newcomer gets no reply to a command it never sent";
}

TEST(ArchiSafety, AMoveWhoseClientFrozeDuringItsCheckNeverStarts) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  const std::uint64_t id = rig.send(moveTo(1.1, -0.55, 1.0, 600.0));
  rig.run(10);
  rig.silent = true;
  rig.run(3000);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  rig.silent = false;
  const auto r = rig.reply(id, 10);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(r->text).find("went away"), std::string::npos) << r->text;
}

TEST(ArchiSafety, AHeartbeatFromTheFutureIsSilence) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(moveTo(1.3, -0.6, 0.3, 3.0)).status, ReplyStatus::kAccepted);
  rig.run(200);
  rig.silent = true;
  rig.segment_->clients[MachineRig::kClient].heartbeat_ns = std::int64_t{1} << 62;
  rig.run(700);
  EXPECT_NE(rig.machine_.state(), MachineState::kMoving) << "the watchdog stopped the move";
  EXPECT_EQ(rig.status().last_motion_result, 2u);
}

TEST(ArchiSafety, GainsStayInARangeAndDoNotChangeWhileMoving) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  link::Command gains = command(CommandType::kSetGains);
  for (const auto& [f, zeta] : {std::pair{0.01, 1.0}, {25.0, 0.1}, {500.0, 1.0}, {25.0, 9.0}}) {
    gains.gains[0] = f;
    gains.gains[1] = zeta;
    EXPECT_EQ(rig.request(gains).reason, RejectReason::kOutOfRange) << f << " Hz, zeta " << zeta;
  }
  ASSERT_EQ(rig.request(moveTo(1.3, -0.6, 0.3, 3.0)).status, ReplyStatus::kAccepted);
  rig.run(100);
  gains.gains[0] = 20.0;
  gains.gains[1] = 1.0;
  const link::Reply moving = rig.request(gains);
  EXPECT_EQ(moving.reason, RejectReason::kBadState) << moving.text;
  EXPECT_EQ(rig.status().natural_frequency, 25.0);
  rig.request(command(CommandType::kAbort));
  rig.runUntil(MachineState::kEnabled, 1000);
  EXPECT_EQ(rig.request(gains).status, ReplyStatus::kAccepted);
  rig.run();
  EXPECT_EQ(rig.status().natural_frequency, 20.0);
}

TEST(ArchiSafety, OnePressReachingTwiceIsLoggedOnceAndALaterOneAgain) {
  MachineRig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::RingReader<link::BroadcastRing<link::Event, link::kEventSlots>, link::Event> events(
      rig.segment_->events, false);
  const auto logged = [&] {
    std::string out;
    link::Event e;
    while (events.next(e)) out += std::string(e.text) + "\n";
    return out;
  };
  const auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
      ++n;
    return n;
  };
  // The console's guard on the press, its button on the release, 80 ms apart.
  rig.pressEstopWord(777);
  rig.run(160);
  rig.pressEstopWord(777);
  rig.run(10);
  ASSERT_EQ(rig.status().state, MachineState::kEstop);
  std::string log = logged();
  EXPECT_EQ(count(log, "E-STOP pressed by pid 777"), 1) << log;
  EXPECT_EQ(count(log, "pressed again"), 0) << log;
  // A second press a second later is another press; another process's at once, too.
  rig.run(2000);
  rig.pressEstopWord(777);
  rig.run(10);
  rig.pressEstopWord(778);
  rig.run(10);
  log = logged();
  EXPECT_EQ(count(log, "E-STOP pressed again by pid 777"), 1) << log;
  EXPECT_EQ(count(log, "E-STOP pressed again by pid 778"), 1) << log;
}

TEST(ArchiSafety, APausesStopIsLoggedAsAPauseAndAnAbortsAsAnAbort) {
  MachineRig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::RingReader<link::BroadcastRing<link::Event, link::kEventSlots>, link::Event> events(
      rig.segment_->events, false);
  std::string log;
  for (const int flags : {1, 0}) {
    ASSERT_EQ(rig.request(moveTo(1.0, -0.52, 1.4, 2.0)).status, ReplyStatus::kAccepted);
    rig.run(200);
    link::Command stop = command(CommandType::kAbort);
    stop.flags = static_cast<std::uint32_t>(flags);
    rig.request(stop);
    ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 4000));
    link::Event e;
    while (events.next(e)) log += std::string(e.text) + "\n";
    EXPECT_NE(log.find(flags == 1 ? "controlled stop (pause)" : "controlled stop (abort)"),
              std::string::npos)
        << log;
  }
}

}  // namespace
}  // namespace nacelle::machine
