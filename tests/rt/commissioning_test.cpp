// SPDX-License-Identifier: GPL-3.0-or-later
// A newly wired robot's first power-up, on virtual time. Commissioning mode: each drive's force
// (torque) sent capped at a share of its limit, jogs at that share of their speed, no moves,
// until the operator leaves the mode. Homing by reference pose: unhomed, slow drive jogs only;
// homed at a fixture pose, the estimate is the robot's true pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "link/command_names.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle {
namespace {

using link::CommandType;
using link::MachineState;
using link::ReplyStatus;
using testing::command;
using testing::jog;

link::Command commissioning(bool on) {
  link::Command c = command(CommandType::kCommissioning);
  c.flags = on ? 1 : 0;
  return c;
}

/// Jogs `axis` at `velocity` for `seconds` (refreshed), then releases it; the largest |force|
/// sent to any drive meanwhile, as the telemetry shows it, and the jog's first reply.
template <class Rig>
double jogPeakForce(Rig& rig, int axis, double velocity, double seconds, link::Reply& first) {
  link::RingReader<link::BroadcastRing<link::TelemetrySample, link::kTelemetrySlots>,
                   link::TelemetrySample>
      reader(rig.segment_->telemetry, true);
  first = rig.request(jog(axis, velocity, false));
  double peak = 0.0;
  const auto drain = [&] {
    link::TelemetrySample s;
    while (reader.next(s))
      for (double f : rig.record(s).applied) peak = std::max(peak, std::abs(f));
  };
  for (int i = 0; i < static_cast<int>(seconds / 0.05); ++i) {
    rig.run(100);
    drain();
    rig.request(jog(axis, velocity, true));
  }
  rig.request(jog(axis, 0.0, true));
  for (int i = 0; i < 20; ++i) {
    rig.run(100);
    drain();
  }
  return peak;
}

TEST(Commissioning, TheForceSentNeverExceedsTheShareAndJogsAreClampedToIt) {
  constexpr double kShare = 0.004;  // 3 N of ARCHI's 750 N: below what a jog asks for
  const double cap = kShare * 750.0;
  link::Reply first;
  double unlimited = 0.0;
  {
    testing::MachineRig rig;
    rig.run(5);
    ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
    unlimited = jogPeakForce(rig, 0, 0.05, 0.5, first);
  }
  ASSERT_GT(unlimited, 1.5 * cap) << "the same jog out of the mode asks for more than the cap";
  testing::MachineRig rig;
  rig.machine_.setCommissioning(kShare);
  rig.run(5);
  EXPECT_DOUBLE_EQ(rig.status().commissioning, kShare) << "said in the status";
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  const double peak = jogPeakForce(rig, 0, 0.05, 0.5, first);
  EXPECT_EQ(first.status, ReplyStatus::kAccepted) << first.text;
  EXPECT_NE(std::string(first.text).find("commissioning: jog speed clamped to 0.002"),
            std::string::npos)
      << first.text;
  EXPECT_LE(peak, cap + 1e-9) << "a command pin above the commissioning limit";
  EXPECT_GT(peak, 0.5 * cap) << "the robot was driven";
}

TEST(Commissioning, MovesWaitUntilTheOperatorLeavesTheMode) {
  testing::MachineRig rig;
  rig.machine_.setCommissioning(0.1);
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::Command move = testing::moveTo(1.0, -0.52, 1.4, 1.0);
  const link::Reply refused = rig.request(move);
  EXPECT_EQ(refused.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(refused.text).find("commissioning mode (10 % of the force and speed"),
            std::string::npos)
      << refused.text;
  EXPECT_EQ(rig.request(link::presetCommand("archi-paper")).status, ReplyStatus::kRejected);
  EXPECT_EQ(rig.request(commissioning(false)).status, ReplyStatus::kAccepted);
  rig.run();
  EXPECT_EQ(rig.status().commissioning, 0.0);
  EXPECT_EQ(rig.request(move).status, ReplyStatus::kAccepted);
  rig.run(100);
  // Not while moving: the limits would change under the move.
  const link::Reply during = rig.request(commissioning(true));
  EXPECT_EQ(during.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(during.text).find("only at rest"), std::string::npos) << during.text;
  EXPECT_TRUE(rig.runUntil(MachineState::kEnabled, 4000));
  EXPECT_EQ(rig.request(commissioning(true)).status, ReplyStatus::kAccepted);
  rig.run();
  EXPECT_DOUBLE_EQ(rig.status().commissioning, 0.1) << "the share it started with";
}

TEST(Commissioning, DextarsTorqueIsCappedToo) {
  testing::DextarRig rig;
  rig.machine_.setCommissioning(0.02);  // 0.16 N·m of 8 N·m
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::Reply first;
  const double peak = jogPeakForce(rig, 1, -0.05, 0.3, first);
  EXPECT_EQ(first.status, ReplyStatus::kAccepted) << first.text;
  EXPECT_LE(peak, 0.02 * 8.0 + 1e-9);
}

link::Command home(double x, double y, double theta) {
  link::Command c = command(CommandType::kHome);
  c.pose[0] = x;
  c.pose[1] = y;
  c.pose[2] = theta;
  return c;
}

TEST(Homing, UnhomedOnlySlowDriveJogsRunAndHomingAtTheFixtureMakesThePoseTrue) {
  // The robot really rests at (1.1, −0.55, 0.2); unhomed, the machine takes it to rest at its
  // reference pose, the paper's start (0.95, −0.5, π/2), as incremental encoders would leave it.
  testing::MachineRig rig(archi::Pose(1.1, -0.55, 0.2));
  rig.machine_.requireHoming();
  rig.run(5);
  EXPECT_EQ(rig.status().homed, 0u);
  EXPECT_NEAR(rig.status().pose[0], 0.95, 1e-4) << "the assumed pose, not the true one";
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  const link::Reply move = rig.request(testing::moveTo(1.0, -0.52, 1.4, 1.0));
  EXPECT_EQ(move.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(move.text).find("not homed"), std::string::npos) << move.text;
  const link::Reply cartesian = rig.request(jog(0, 0.05, false));
  EXPECT_EQ(cartesian.status, ReplyStatus::kRejected) << "no Cartesian jog on an assumed pose";
  const link::Reply drive = rig.request(jog(4, 0.05, false));  // drive 2
  EXPECT_EQ(drive.status, ReplyStatus::kAccepted) << drive.text;
  EXPECT_NE(std::string(drive.text).find("not homed: jog speed clamped to 0.020"),
            std::string::npos)
      << drive.text;
  rig.request(jog(4, 0.0, true));
  rig.runUntil(MachineState::kEnabled, 2000);
  // Homing wants the drives off.
  EXPECT_EQ(rig.request(home(1.1, -0.55, 0.2)).status, ReplyStatus::kRejected);
  rig.request(command(CommandType::kDisable));
  rig.run(2);
  // Where it really is: the drive 2 jog moved it a little from (1.1, −0.55, 0.2), so the
  // fixture is where the plant says.
  const link::Reply bad = rig.request(home(5.0, -0.55, 0.2));
  EXPECT_EQ(bad.status, ReplyStatus::kRejected) << "an unreachable fixture";
  const link::Reply homed = rig.request(home(1.1, -0.55, 0.2));
  ASSERT_EQ(homed.status, ReplyStatus::kAccepted) << homed.text;
  EXPECT_NE(std::string(homed.text).find("drive offsets moved by"), std::string::npos)
      << homed.text;
  rig.run(5);
  const link::Status s = rig.status();
  EXPECT_EQ(s.homed, 1u);
  EXPECT_NEAR(s.pose[0], 1.1, 2e-3);
  EXPECT_NEAR(s.pose[1], -0.55, 2e-3);
  EXPECT_NEAR(s.pose[2], 0.2, 5e-3);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  EXPECT_EQ(rig.request(testing::moveTo(1.0, -0.52, 1.4, 1.0)).status, ReplyStatus::kAccepted);
}

TEST(Homing, AnAbsoluteRobotNeedsNoneAndRefusesIt) {
  testing::MachineRig rig;
  rig.run(5);
  EXPECT_EQ(rig.status().homed, 1u);
  const link::Reply r = rig.request(home(0.95, -0.5, 1.5707963));
  EXPECT_EQ(r.status, ReplyStatus::kRejected);
  EXPECT_EQ(r.reason, link::RejectReason::kUnsupported);
}

TEST(Homing, DextarHomesAtItsFixturePointToo) {
  testing::DextarRig rig(five_bar::Point(0.02, 0.13));
  rig.machine_.requireHoming();
  rig.run(5);
  EXPECT_NEAR(rig.status().pose[1], 0.15, 1e-4) << "the assumed reference point";
  const link::Reply homed = rig.request(home(0.02, 0.13, 0.0));
  ASSERT_EQ(homed.status, ReplyStatus::kAccepted) << homed.text;
  rig.run(5);
  EXPECT_NEAR(rig.status().pose[0], 0.02, 1e-3);
  EXPECT_NEAR(rig.status().pose[1], 0.13, 1e-3);
}

template <class Rig>
std::string eventsOf(const Rig& rig) {
  link::RingReader<link::BroadcastRing<link::Event, link::kEventSlots>, link::Event> reader(
      rig.segment_->events, false);
  std::string out;
  link::Event e;
  while (reader.next(e)) out += std::string("\n") + e.text;
  return out;
}

using SwitchRig = testing::BasicMachineRig<config::DextarConfig, drives::SimulatedDextarMotors,
                                           machine::DextarMachine, machine::DextarMachineSettings,
                                           five_bar::Point>;

/// A DexTAR config homed on switches a few degrees on from where the motors rest at `start`,
/// searched for upwards; with `index`, an index mark 0.01 rad below each switch's release.
struct SwitchSetup {
  config::DextarConfig config = config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  five_bar::Point start{0.02, 0.14};  // away from the reference point (0, 0.15) assumed unhomed
  double switch_at[2] = {}, index_at[2] = {};

  explicit SwitchSetup(bool index, bool final_move) {
    five_bar::Joints q0;
    EXPECT_TRUE(five_bar::FiveBarKinematics(config.model).inverse(start, q0));
    for (int i = 0; i < 2; ++i) {
      switch_at[i] = q0[i] + (i == 0 ? 0.05 : 0.04);
      index_at[i] = switch_at[i] - 0.01;
    }
    config.hardware.reference_homing = true;
    config.hardware.switch_homing = true;
    config.hardware.home_use_index = index;
    config.hardware.home_final_move = final_move;
    // With the index, what the config gives is where the index is.
    const double* at = index ? index_at : switch_at;
    config.hardware.home_switch_position = {at[0], at[1]};
    config.hardware.home_search_velocity = {0.2, 0.2};
  }
  /// The switches and index marks on the simulated motors, whose incremental encoders powered
  /// up reading anything.
  void wire(SwitchRig& rig, bool index_wired = true) const {
    plant::SimulatedHoming h;
    h.switches = true;
    h.index = index_wired;
    h.switch_at = {switch_at[0], switch_at[1]};
    h.index_at = {index_at[0], index_at[1]};
    h.encoder_shift = {0.37, -0.52};
    rig.drives_.setHoming(h);
    rig.machine_.requireHoming(link::HomingMethod::kSwitches);
  }
};

/// Enables, homes on the switches and runs until the homing (and its final move) ended.
link::Status homeOnSwitches(SwitchRig& rig) {
  rig.run(5);
  EXPECT_EQ(rig.status().homed, 0u);
  EXPECT_EQ(rig.status().homing, link::HomingMethod::kSwitches);
  EXPECT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::Command home_on_switches = command(CommandType::kHome);
  home_on_switches.flags = 1;
  const link::Reply started = rig.request(home_on_switches);
  EXPECT_EQ(started.status, ReplyStatus::kAccepted) << started.text;
  // Search, latch (and index), next motor, rest, the final move: seconds of the robot's time.
  for (int i = 0; i < 12000; ++i) {
    rig.run();
    const link::Status s = rig.status();
    if (s.state == MachineState::kFault) break;
    if (s.homed == 1 && s.state == MachineState::kEnabled) break;
  }
  return rig.status();
}

TEST(Homing, DextarHomesOnItsSwitchesAMotorAtATimeThenMovesToItsReferencePoint) {
  const SwitchSetup setup(false, true);
  SwitchRig rig(setup.config, setup.start);
  setup.wire(rig);
  rig.run(5);
  EXPECT_GT(
      std::hypot(rig.status().pose[0] - setup.start.x(), rig.status().pose[1] - setup.start.y()),
      0.01)
      << "unhomed, the estimate is the reference point, not where the robot is";
  const link::Status s = homeOnSwitches(rig);
  ASSERT_EQ(s.homed, 1u) << s.fault << eventsOf(rig);
  EXPECT_EQ(s.state, MachineState::kEnabled) << s.fault;
  EXPECT_EQ(s.last_motion_result, 1u) << "the final move done";
  // LinuxCNC's final move: at the reference point, by the estimate and in truth.
  five_bar::Point truth;
  ASSERT_TRUE(rig.drives_.truePlatform(truth));
  EXPECT_NEAR(s.pose[0], 0.0, 1e-4);
  EXPECT_NEAR(s.pose[1], 0.15, 1e-4);
  EXPECT_NEAR(truth.x(), 0.0, 1e-3) << "the estimate is the platform's true position";
  EXPECT_NEAR(truth.y(), 0.15, 1e-3);
  EXPECT_EQ(rig.request(testing::moveTo(0.0, 0.14, 0.0, 1.0)).status, ReplyStatus::kAccepted)
      << "moves once homed";
}

TEST(Homing, WithTheIndexTheLatchIsTheIndexPulseAfterTheSwitch) {
  const SwitchSetup setup(true, false);
  SwitchRig rig(setup.config, setup.start);
  setup.wire(rig);
  const link::Status s = homeOnSwitches(rig);
  ASSERT_EQ(s.homed, 1u) << s.fault << eventsOf(rig);
  EXPECT_NE(eventsOf(rig).find("homed: on the switches and index pulses"), std::string::npos);
  five_bar::Point truth;
  ASSERT_TRUE(rig.drives_.truePlatform(truth));
  // No final move: where the last latch left it. The estimate is the truth to a fraction of a
  // millimetre: latched at the switches instead, the offsets would be 0.01 rad out.
  EXPECT_NEAR(s.pose[0], truth.x(), 2e-4);
  EXPECT_NEAR(s.pose[1], truth.y(), 2e-4);
  EXPECT_GT(std::hypot(truth.x() - 0.0, truth.y() - 0.15), 0.005) << "no final move";
}

TEST(Homing, AnIndexThatIsNotWiredFaultsNamingTheMotor) {
  const SwitchSetup setup(true, true);
  SwitchRig rig(setup.config, setup.start);
  setup.wire(rig, false);
  const link::Status s = homeOnSwitches(rig);
  EXPECT_EQ(s.state, MachineState::kFault);
  EXPECT_EQ(s.homed, 0u);
  EXPECT_NE(std::string(s.fault).find("motor 1: hardware.home_use_index"), std::string::npos)
      << s.fault;
}

TEST(Homing, ArchisCarriagesCannotHomeOnSwitchesAlone) {
  testing::MachineRig rig;
  rig.machine_.requireHoming();
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::Command c = command(CommandType::kHome);
  c.flags = 1;
  const link::Reply r = rig.request(c);
  EXPECT_EQ(r.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(r.text).find("reference pose"), std::string::npos) << r.text;
}

}  // namespace
}  // namespace nacelle
