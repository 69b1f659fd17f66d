// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt's state machine, commands, watchdog, dead-man and supervisor, on virtual time.
#include <gtest/gtest.h>

#include <cstring>

#include "link/command_names.hpp"
#include "link/link_names.hpp"
#include "rt/machine_rig.hpp"
#include "telemetry/comparison_report.hpp"

namespace nacelle::machine {
namespace {

using link::CommandType;
using link::MachineState;
using link::RejectReason;
using link::ReplyStatus;
using testing::command;
using testing::MachineRig;
using testing::moveTo;

TEST(ArchiMachine, StartsDisabledAndEnablesToHoldWhereItIs) {
  MachineRig rig;
  rig.run(10);
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled);
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.run(200);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  const link::Status s = rig.status();
  EXPECT_NEAR(s.pose[0], 0.95, 1e-4);
  EXPECT_NEAR(s.pose[2], std::numbers::pi / 2, 1e-3);
}

TEST(ArchiMachine, MoveIsCheckedThenRunsToItsGoal) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  const std::uint64_t id = rig.send(moveTo(1.1, -0.55, 1.0, 0.5));
  const auto r = rig.reply(id);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, ReplyStatus::kAccepted) << r->text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kMoving);
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 2000));
  const link::Status s = rig.status();
  EXPECT_EQ(s.last_motion_id, id);
  EXPECT_EQ(s.last_motion_result, 1u);  // done
  EXPECT_NEAR(s.pose[0], 1.1, 1e-4);
  EXPECT_NEAR(s.pose[1], -0.55, 1e-4);
  EXPECT_NEAR(s.pose[2], 1.0, 1e-3);
}

// A client told a jog's end apart from a refusal by parsing the reply's prose; the reason
// on the wire says it now, the text says why for people.
TEST(ArchiMachine, ARefreshAfterTheJogEndedSaysSoByItsReasonAndWhyInItsText) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  link::Command jog = command(CommandType::kJog);
  jog.velocity = 0.05;
  ASSERT_EQ(rig.request(jog).status, ReplyStatus::kAccepted);
  link::Command refresh = jog;
  refresh.flags = link::kJogContinue;
  rig.run(1200);  // 0.6 s unrefreshed: the dead-man expires and the jog stops
  const link::Reply late = rig.request(refresh);
  EXPECT_EQ(late.status, ReplyStatus::kRejected);
  EXPECT_EQ(late.reason, RejectReason::kJogEnded) << late.text;
  EXPECT_STREQ(late.text,
               "jog ended: its dead-man expired (release and press again to start a new one)");
  EXPECT_EQ(link::reasonName(late.reason), "jog-ended");
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 2000));
  const link::Reply after_stop = rig.request(refresh);
  EXPECT_EQ(after_stop.reason, RejectReason::kJogEnded) << after_stop.text;
  // A press is no refresh: refused for what it asks, never as an ended jog.
  jog.velocity = 1e3;
  EXPECT_EQ(rig.request(jog).reason, RejectReason::kOutOfRange);
}

TEST(ArchiMachine, BadCommandsAreRejectedWithTheRightReason) {
  MachineRig rig;
  // Before enabling: motion makes no sense.
  EXPECT_EQ(rig.request(moveTo(1.1, -0.55, 1.0, 0.5)).reason, RejectReason::kBadState);
  link::Command jog = command(CommandType::kJog);
  jog.velocity = 0.1;
  EXPECT_EQ(rig.request(jog).reason, RejectReason::kBadState);
  rig.request(command(CommandType::kEnable));

  struct Case {
    link::Command c;
    RejectReason reason;
    const char* words;
  };
  link::Command nan_jog = command(CommandType::kJog);
  nan_jog.velocity = std::nan("");
  link::Command fast_jog = command(CommandType::kJog);
  fast_jog.velocity = 5.0;
  link::Command bad_axis = command(CommandType::kJog);
  bad_axis.axis = 9;
  const link::Command bad_strategy = link::settingsCommand({{"strategy", 7}});
  const link::Command nan_preload =
      link::settingsCommand({{"preload", std::numeric_limits<double>::infinity()}});
  const link::Command twice = link::settingsCommand({{"preload", 1}, {"preload", 2}});
  const link::Command garbage_name = [] {
    link::Command c = link::settingsCommand({{"preload", 1}});
    std::memset(c.settings[0].name, 'x', sizeof c.settings[0].name);  // no NUL in the field
    return c;
  }();
  link::Command too_many = link::settingsCommand({{"preload", 1}});
  too_many.setting_count = 99;
  link::Command bad_gains = command(CommandType::kSetGains);
  bad_gains.gains[0] = 900.0;
  bad_gains.gains[1] = 1.0;
  link::Command unknown{};
  unknown.type = static_cast<CommandType>(99);
  const Case cases[] = {
      {moveTo(1.1, std::nan(""), 1.0, 0.5), RejectReason::kNotFinite, "not finite"},
      {moveTo(1.1, -0.95, 1.0, 0.5), RejectReason::kUnreachable, "unreachable"},
      {moveTo(1.35, -0.65, 0.0, 0.25), RejectReason::kLimit, "limit 2.500 m/s"},
      {moveTo(1.1, -0.55, 1.0, -1.0), RejectReason::kOutOfRange, "duration"},
      {moveTo(1.1, -0.55, 1.0, 0.5, 9), RejectReason::kOutOfRange, "profile"},
      {nan_jog, RejectReason::kNotFinite, "not finite"},
      {fast_jog, RejectReason::kOutOfRange, "jog limit"},
      {bad_axis, RejectReason::kOutOfRange, "axis"},
      {bad_strategy, RejectReason::kOutOfRange, "strategy"},
      {nan_preload, RejectReason::kNotFinite, "preload"},
      {bad_gains, RejectReason::kOutOfRange, "gains"},
      {twice, RejectReason::kOutOfRange, "given twice"},
      {garbage_name, RejectReason::kUnsupported, "has no setting 'xxxxxxxxxxxxxxxxxxxxxxxx'"},
      {too_many, RejectReason::kOutOfRange, "99 settings"},
      {link::settingsCommand({{"eta1", 1}}), RejectReason::kUnsupported, "has no setting 'eta1'"},
      {link::presetCommand("dextar-crossing"), RejectReason::kOutOfRange,
       "ARCHI has archi-paper and archi-paper-return"},
      {link::experimentCommand("crossing-map", ""), RejectReason::kUnsupported,
       "ARCHI runs strategy-comparison"},
      {unknown, RejectReason::kUnknownCommand, "unknown"},
  };
  for (const Case& c : cases) {
    const link::Reply r = rig.request(c.c);
    EXPECT_EQ(r.status, ReplyStatus::kRejected) << c.words;
    EXPECT_EQ(r.reason, c.reason) << r.text;
    EXPECT_NE(std::string(r.text).find(c.words), std::string::npos) << r.text;
  }
  rig.run(100);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << "rejections change nothing";
}

TEST(ArchiMachine, CommandsOfAPreviousClientGenerationAreDropped) {
  MachineRig rig;
  rig.send(command(CommandType::kEnable), /*generation=*/0);
  rig.run(10);
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled);
  link::Reply r;
  EXPECT_FALSE(rig.segment_->clients[MachineRig::kClient].replies.pop(r));
}

TEST(ArchiMachine, EstopStartsTheStopInTheCycleThatReadsIt) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(moveTo(1.35, -0.65, 0.0, 0.4)).status, ReplyStatus::kAccepted);
  rig.run(300);  // mid-move, at speed
  ASSERT_EQ(rig.machine_.state(), MachineState::kMoving);
  rig.send(command(CommandType::kEstop));
  rig.run(1);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  EXPECT_EQ(rig.status().motion, link::MotionKind::kStop) << "a controlled stop from speed";
  EXPECT_FALSE(rig.machine_.drivesOff());
  // At most 1.6 m/s / 20 m/s² = 80 ms to a stop, then the drives are off, still in E-STOP.
  for (int i = 0; i < 200 && !rig.machine_.drivesOff(); ++i) rig.run();
  EXPECT_TRUE(rig.machine_.drivesOff());
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  EXPECT_EQ(rig.status().last_motion_result, 2u);  // stopped
  EXPECT_EQ(rig.status().estop_pid, ::getpid());
  EXPECT_EQ(rig.status().estop_slot, 1u) << "slot 0, + 1";
}

TEST(ArchiMachine, EstopIsLatchedUntilAnExplicitReset) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  rig.request(command(CommandType::kEstop));
  rig.run(5);
  ASSERT_EQ(rig.machine_.state(), MachineState::kEstop);
  ASSERT_TRUE(rig.machine_.drivesOff());
  const link::Reply enable = rig.request(command(CommandType::kEnable));
  EXPECT_EQ(enable.status, ReplyStatus::kRejected);
  EXPECT_EQ(enable.reason, RejectReason::kBadState);
  EXPECT_NE(std::string(enable.text).find("E-STOP latched"), std::string::npos) << enable.text;
  rig.request(command(CommandType::kDisable));  // not a way out either
  rig.run(10);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  EXPECT_EQ(rig.request(command(CommandType::kReset)).status, ReplyStatus::kAccepted);
  rig.run(2);
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled);
  EXPECT_EQ(rig.status().estop_pid, 0);
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
}

TEST(ArchiMachine, EstopWhileDisabledIsLatchedToo) {
  MachineRig rig;
  rig.run(5);
  rig.pressEstopWord(777);
  rig.run(1);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  EXPECT_EQ(rig.status().estop_pid, 777);
  EXPECT_EQ(rig.status().estop_slot, 0u) << "through the header word";
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).reason, RejectReason::kBadState);
}

TEST(ArchiMachine, EstopWordNeedsNoSlotAndBeatsAFullCommandRing) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(moveTo(1.3, -0.6, 0.3, 3.0)).status, ReplyStatus::kAccepted);
  rig.run(1200);  // cruising
  // Every slot's ring full of refused commands: the word is read before any of them.
  for (int i = 0; i < static_cast<int>(link::kCommandSlots); ++i)
    rig.send(moveTo(1.1, std::nan(""), 0.0, 1.0));
  rig.pressEstopWord();
  rig.run(1);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  const link::Status s = rig.status();
  EXPECT_EQ(s.motion, link::MotionKind::kStop);
}

TEST(ArchiMachine, EstopDuringAStopOrAFaultStaysLatched) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(moveTo(1.3, -0.6, 0.3, 3.0)).status, ReplyStatus::kAccepted);
  rig.run(400);
  rig.request(command(CommandType::kAbort));
  ASSERT_EQ(rig.machine_.state(), MachineState::kStopping);
  rig.pressEstopWord();
  rig.run(1);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  for (int i = 0; i < 400 && !rig.machine_.drivesOff(); ++i) rig.run();
  EXPECT_TRUE(rig.machine_.drivesOff()) << "the abort's stop ends with the drives off";
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
}

TEST(ArchiMachine, JogWithoutRefreshStopsByItself) {
  MachineRig rig(archi::Pose(1.1, -0.55, 0.5));
  rig.request(command(CommandType::kEnable));
  link::Command jog = command(CommandType::kJog);
  jog.axis = 0;
  jog.velocity = 0.2;
  ASSERT_EQ(rig.request(jog).status, ReplyStatus::kAccepted);
  rig.run(100);
  EXPECT_EQ(rig.machine_.state(), MachineState::kMoving);
  const double x0 = rig.status().pose[0];
  // No refresh: after the 0.2 s dead-man the jog ramps down and holds.
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 1000));
  const double x1 = rig.status().pose[0];
  rig.run(400);
  EXPECT_GT(x1, x0);
  EXPECT_NEAR(rig.status().pose[0], x1, 2e-4) << "held, not creeping on";
}

TEST(ArchiMachine, DriveJogMovesTheNacelleSoThatDriveFollows) {
  MachineRig rig(archi::Pose(1.1, -0.55, 0.5));
  rig.request(command(CommandType::kEnable));
  rig.run(100);
  const telemetry::ArchiRecord before = rig.lastRecord();
  link::Command jog = command(CommandType::kJog);
  jog.axis = 3 + 1;  // drive 2
  jog.velocity = 0.1;
  for (int i = 0; i < 8; ++i) {  // refreshed every 50 ms for 0.4 s
    ASSERT_EQ(rig.request(jog).status, ReplyStatus::kAccepted);
    rig.run(100);
  }
  EXPECT_GT(rig.lastRecord().q[1] - before.q[1],
            0.02);  // drive 2 moved forward by about 0.1 m/s × 0.4 s
}

TEST(ArchiMachine, SilentOwnerTriggersTheWatchdogStop) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(moveTo(1.3, -0.6, 0.3, 3.0)).status, ReplyStatus::kAccepted);
  rig.run(200);
  rig.silent = true;  // the client process froze or died
  // 0.25 s (500 cycles) of silence, then a controlled stop, then hold.
  rig.run(600);
  EXPECT_NE(rig.machine_.state(), MachineState::kMoving);
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 1000));
  EXPECT_EQ(rig.status().last_motion_result, 2u);
  EXPECT_LT(rig.status().pose[0], 1.25) << "stopped well short of the goal";
}

TEST(ArchiMachine, SupervisorFaultsOnFollowingErrorAndResetRecovers) {
  // Gains below what SetGains accepts, allowed here to make the supervisor trip.
  machine::MachineSettings loose;
  loose.min_natural_frequency = 0.1;
  MachineRig rig(archi::Pose(0.95, -0.5, std::numbers::pi / 2), loose);
  rig.request(command(CommandType::kEnable));
  // Gains so soft (0.5 Hz) that the 3 % model mismatch alone lets the paper's move lag by
  // more than the 5 mm trip.
  link::Command soft = command(CommandType::kSetGains);
  soft.gains[0] = 0.5;
  soft.gains[1] = 1.0;
  ASSERT_EQ(rig.request(soft).status, ReplyStatus::kAccepted);
  ASSERT_EQ(rig.request(moveTo(1.35, -0.65, 0.0, 0.4)).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kFault, 2000));
  EXPECT_EQ(rig.status().last_motion_result, 3u);  // faulted
  EXPECT_NE(std::string(rig.status().fault).find("following error"), std::string::npos);
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).reason, RejectReason::kBadState);
  rig.request(command(CommandType::kReset));
  rig.run(5);
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled);
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
}

TEST(ArchiMachine, JogIntoALimitStopsBeforeIt) {
  // Jog down towards the vertical-arm margin: the stopping point is checked ahead.
  MachineRig rig(archi::Pose(1.1, -0.75, 0.0));
  rig.request(command(CommandType::kEnable));
  link::Command jog = command(CommandType::kJog);
  jog.axis = 1;
  jog.velocity = -0.2;
  for (int i = 0; i < 40 && rig.machine_.state() != MachineState::kEnabled; ++i) {
    rig.request(jog);
    rig.run(50);
  }
  rig.run(400);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  const archi::PoseVerdict v =
      archi::ArchiWorkspace(rig.config_.model)
          .check(archi::Pose(rig.status().pose[0], rig.status().pose[1], rig.status().pose[2]));
  EXPECT_TRUE(v.ok()) << archi::describe(v);
}

TEST(ArchiMachine, ComparisonRunsEachStrategyAndReturnsToTheStart) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  rig.request(link::settingsCommand({{"strategy", 0}}));
  const link::Reply r = rig.request(link::experimentCommand("strategy-comparison", "archi-paper"));
  ASSERT_EQ(r.status, ReplyStatus::kAccepted) << r.text;
  link::Status s;
  for (int i = 0; i < 80000; ++i) {  // 40 s of robot time at most
    rig.run();
    s = rig.status();
    if (s.experiment.state != link::ExperimentState::kRunning) break;
  }
  ASSERT_EQ(s.experiment.state, link::ExperimentState::kDone) << s.experiment.text;
  EXPECT_EQ(s.experiment.steps_done, 3u);
  const telemetry::ComparisonReport report = rig.experimentReport<telemetry::ComparisonReport>();
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(report.runs[k].strategy, static_cast<std::uint32_t>(k));
    EXPECT_EQ(report.runs[k].measured, 1u);
    EXPECT_EQ(report.runs[k].samples, 799u) << "the cycles strictly inside the 400 ms move";
    EXPECT_LT(report.runs[k].max_error_xy_mm, 2.5);
  }
  EXPECT_LT(report.runs[2].peak_force, report.runs[1].peak_force);
  EXPECT_LT(report.runs[1].peak_force, report.runs[0].peak_force);
  EXPECT_LT(report.runs[1].peak_null_projection, 1e-6) << "min-2 has no null-space component";
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(report.end[i], report.start[i], 1e-9);
  EXPECT_NEAR(s.pose[0], report.start[0], 1e-4) << "the robot is back where it started";
  EXPECT_EQ(rig.lastRecord().strategy, 0u) << "the operator's strategy is restored";
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
}

TEST(ArchiMachine, ComparisonStopsCleanlyOnAbort) {
  MachineRig rig;
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(link::experimentCommand("strategy-comparison", "archi-paper")).status,
            ReplyStatus::kAccepted);
  rig.run(2000);  // into the first run's return
  rig.request(command(CommandType::kAbort));
  rig.run(400);
  EXPECT_EQ(rig.status().experiment.state, link::ExperimentState::kFailed);
  EXPECT_NE(std::string(rig.status().experiment.text).find("abort"), std::string::npos);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  rig.run(4000);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled) << "nothing more runs after the abort";
}

TEST(ArchiMachine, StrategySwitchReachesTheController) {
  MachineRig rig;
  ASSERT_EQ(rig.request(link::settingsCommand({{"strategy", 2}}, 0.05)).status,
            ReplyStatus::kAccepted);
  rig.run(2);
  EXPECT_EQ(rig.lastRecord().strategy, 2u);
  // Two settings in one command: both or neither. A preload beyond the limit refuses the
  // strategy beside it too.
  const link::Reply both = rig.request(link::settingsCommand({{"strategy", 0}, {"preload", 5e3}}));
  EXPECT_EQ(both.reason, RejectReason::kOutOfRange) << both.text;
  rig.run(2);
  EXPECT_EQ(rig.lastRecord().strategy, 2u) << "a refused command changes nothing";
  ASSERT_EQ(rig.request(link::settingsCommand({{"strategy", 1}, {"preload", 30}})).status,
            ReplyStatus::kAccepted);
  rig.run(2);
  EXPECT_EQ(rig.lastRecord().strategy, 1u);
  EXPECT_EQ(rig.lastRecord().preload, 30.0);
}

}  // namespace
}  // namespace nacelle::machine
