// SPDX-License-Identifier: GPL-3.0-or-later
// The drives' lifecycle in nacelle-rt's machine, on virtual time: an enable waits for every
// amplifier's ready and names the one that never comes, an amplifier fault or a lost ready
// faults the machine naming the drive, Reset waits for the amplifier, feedback that is not a
// number faults naming the drive, and the hardware e-stop chain latches the e-stop in the cycle
// it opens. The amplifiers are the simulated plant's, with scripted ready and fault signals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "rt/machine_rig.hpp"

namespace nacelle {
namespace {

using link::CommandType;
using link::MachineState;
using link::ReplyStatus;
using testing::command;
using testing::jog;

/// The simulated drives behind amplifiers whose ready and fault the test sets; ready follows
/// the enable after `ready_delay` cycles unless held off.
class ScriptedArchiDrives final : public drives::DriveInterface {
 public:
  ScriptedArchiDrives(const archi::ArchiModel& model, const plant::ArchiPlantSettings& settings,
                      double period, const archi::Pose& start)
      : plant_(model, settings, period, start) {}

  drives::DriveReadout read() override {
    drives::DriveReadout r = plant_.read();
    r.ready = (enabled_cycles_ >= ready_delay ? drives::kAllDrives : 0u) & ~never_ready & ~fault;
    r.faulted = fault;
    r.limit_min_open = limit_min_open;
    r.limit_max_open = limit_max_open;
    if (nan_drive >= 0) r.position[nan_drive] = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  void write(const archi::DriveVector& force, bool enabled) override {
    enabled_cycles_ = enabled ? enabled_cycles_ + 1 : 0;
    plant_.write(force, enabled);
  }

  int ready_delay = 3;
  std::uint32_t never_ready = 0, fault = 0;
  std::uint32_t limit_min_open = 0, limit_max_open = 0;
  int nan_drive = -1;

 private:
  drives::SimulatedArchiDrives plant_;
  int enabled_cycles_ = 0;
};

class Rig : public testing::BasicMachineRig<config::ArchiConfig, ScriptedArchiDrives,
                                            machine::ArchiMachine, machine::MachineSettings,
                                            archi::Pose> {
 public:
  Rig()
      : BasicMachineRig(config::loadArchiConfig(config::defaultRobotConfig("archi")),
                        archi::Pose(0.95, -0.5, std::numbers::pi / 2)) {}
};

TEST(AmplifierHandshake, AnEnableWaitsForEveryAmplifiersReady) {
  Rig rig;
  rig.run(5);
  const std::uint64_t id = rig.send(command(CommandType::kEnable));
  rig.run(2);
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled) << "the amplifiers are not ready yet";
  EXPECT_FALSE(rig.machine_.drivesOff()) << "their enables are out";
  // The reply waits for them: a client told "enabled" finds the machine enabled.
  const auto reply = rig.reply(id, 10);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, ReplyStatus::kAccepted) << reply->text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
}

TEST(AmplifierHandshake, AnAmplifierThatNeverReportsReadyFailsTheEnableNamingIt) {
  Rig rig;
  rig.drives_.never_ready = 1u << 2;  // drive 3
  rig.run(5);
  const std::uint64_t id = rig.send(command(CommandType::kEnable));
  rig.run(static_cast<int>(0.19 * rig.config_.control.rate));
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled) << "still waiting within 200 ms";
  // The enable's own reply says it failed, and why (it was accepted at once before, and the
  // fault came 200 ms after `nacelle-ctl enable` had exited 0).
  const auto reply = rig.reply(id, static_cast<int>(0.03 * rig.config_.control.rate));
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, ReplyStatus::kRejected);
  EXPECT_EQ(std::string(reply->text), "enable failed: drive 3 did not become ready within 200 ms");
  rig.run();
  const link::Status s = rig.status();
  EXPECT_EQ(s.state, MachineState::kFault);
  EXPECT_EQ(std::string(s.fault), "drive 3 did not become ready within 200 ms");
  EXPECT_EQ(s.fault_drives, 1u << 2);
  EXPECT_TRUE(rig.machine_.drivesOff()) << "every enable dropped";
}

TEST(AmplifierHandshake, AnEstopWhileAnEnableWaitsAnswersItRefused) {
  Rig rig;
  rig.drives_.never_ready = 1u << 0;
  rig.run(5);
  const std::uint64_t id = rig.send(command(CommandType::kEnable));
  rig.run(3);
  rig.pressEstopWord();
  const auto reply = rig.reply(id, 5);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(reply->text).find("e-stop"), std::string::npos) << reply->text;
}

TEST(AmplifierHandshake, AFaultOnDrive2WhileEnabledFaultsNamingItAndResetWaitsForTheAmplifier) {
  Rig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 10));
  rig.drives_.fault = 1u << 1;
  rig.run(2);
  EXPECT_EQ(rig.machine_.state(), MachineState::kFault);
  EXPECT_TRUE(rig.machine_.drivesOff());
  EXPECT_EQ(std::string(rig.status().fault), "drive 2: amplifier fault");
  EXPECT_EQ(rig.status().fault_drives, 1u << 1);
  const link::Reply early = rig.request(command(CommandType::kReset));
  EXPECT_EQ(early.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(early.text).find("drive 2 still reports an amplifier fault"),
            std::string::npos)
      << early.text;
  rig.drives_.fault = 0;  // cleared at the amplifier
  rig.run(2);
  EXPECT_EQ(rig.request(command(CommandType::kReset)).status, ReplyStatus::kAccepted);
  EXPECT_TRUE(rig.runUntil(MachineState::kDisabled, 5));
}

TEST(AmplifierHandshake, ALostReadyWhileEnabledFaultsNamingTheDrive) {
  Rig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 10));
  rig.drives_.never_ready = 1u << 3;
  rig.run(2);
  EXPECT_EQ(rig.machine_.state(), MachineState::kFault);
  EXPECT_EQ(std::string(rig.status().fault), "drive 4: its amplifier is no longer ready");
}

TEST(AmplifierHandshake, FeedbackThatIsNotANumberFaultsNamingTheDrive) {
  Rig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 10));
  rig.drives_.nan_drive = 0;
  rig.run(2);
  EXPECT_EQ(rig.machine_.state(), MachineState::kFault);
  EXPECT_EQ(std::string(rig.status().fault), "drive 1: its position feedback is not finite");
  EXPECT_EQ(rig.status().fault_drives, 1u);
  for (double p : rig.status().pose) EXPECT_TRUE(std::isfinite(p)) << "the estimate stays sane";
}

TEST(AmplifierHandshake, TheEstopChainLatchesTheEstopInTheCycleItOpensAndHoldsReset) {
  Rig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 10));
  rig.machine_.setEstopChain(false);
  rig.run();
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop) << "in the cycle that saw it";
  ASSERT_TRUE(rig.runUntil(MachineState::kEstop, 1));
  for (int i = 0; i < 2000 && !rig.machine_.drivesOff(); ++i) {
    rig.machine_.setEstopChain(false);
    rig.run();
  }
  EXPECT_TRUE(rig.machine_.drivesOff());
  const link::Reply held = rig.request(command(CommandType::kReset));
  EXPECT_EQ(held.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(held.text).find("e-stop chain is open"), std::string::npos) << held.text;
  rig.machine_.setEstopChain(true);
  rig.run();
  EXPECT_EQ(rig.request(command(CommandType::kReset)).status, ReplyStatus::kAccepted);
  EXPECT_TRUE(rig.runUntil(MachineState::kDisabled, 5));
}

/// Holds a jog of `axis` for `seconds`; the last reply, and how far drive `drive` went (m).
link::Reply holdJog(Rig& rig, int axis, double velocity, double seconds, int drive, double& moved) {
  const double before = rig.status().cycle > 0 ? rig.drives_.read().position[drive] : 0.0;
  link::Reply r = rig.request(jog(axis, velocity, false));
  for (int i = 0; i < static_cast<int>(seconds / 0.05) && r.status == ReplyStatus::kAccepted &&
                  rig.machine_.state() == MachineState::kMoving;
       ++i) {
    rig.run(100);
    r = rig.request(jog(axis, velocity, true));
  }
  rig.request(jog(axis, 0.0, true));
  rig.runUntil(MachineState::kEnabled, 2000);
  moved = rig.drives_.read().position[drive] - before;
  return r;
}

TEST(LimitSwitches, OneThatOpensWhileEnabledFaultsNamingTheDriveAndTheEnd) {
  Rig rig;
  rig.run(5);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.drives_.limit_max_open = 1u << 1;  // drive 2, at its max end
  rig.run(2);
  const link::Status s = rig.status();
  EXPECT_EQ(s.state, MachineState::kFault);
  EXPECT_EQ(std::string(s.fault), "drive 2: its max-end limit switch opened");
  EXPECT_EQ(s.fault_drives, 1u << 1);
  EXPECT_TRUE(rig.machine_.drivesOff());
}

TEST(LimitSwitches, WhileOneIsOpenOnlyRecoveryEnablesAndOnlyJogsAwayFromItRun) {
  Rig rig;
  rig.drives_.limit_max_open = 1u << 3;  // drive 4's max end: the robot rests against it
  rig.run(5);
  const link::Reply plain = rig.request(command(CommandType::kEnable));
  EXPECT_EQ(plain.status, ReplyStatus::kRejected);
  EXPECT_EQ(plain.reason, link::RejectReason::kLimit);
  EXPECT_NE(std::string(plain.text).find("drive 4's max-end limit switch is open"),
            std::string::npos)
      << plain.text;
  ASSERT_EQ(rig.request(command(CommandType::kEnableRecovery)).status, ReplyStatus::kAccepted);
  rig.run(2);
  EXPECT_EQ(rig.status().recovery, 1u);
  EXPECT_EQ(rig.request(testing::moveTo(1.0, -0.52, 1.4, 1.0)).status, ReplyStatus::kRejected)
      << "no moves";
  // Towards it (drive 4 in +): stopped at once with the reason.
  double moved = 0.0;
  holdJog(rig, 6, 0.01, 0.3, 3, moved);
  EXPECT_LT(moved, 0.5e-3) << "drive 4 barely moved towards its open switch";
  // Away from it (drive 4 in −): runs, slowly.
  holdJog(rig, 6, -0.01, 0.3, 3, moved);
  EXPECT_LT(moved, -1e-3) << "drive 4 moved away";
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  // Closed again: recovery ends, moves are back.
  rig.drives_.limit_max_open = 0;
  rig.run(2);
  EXPECT_EQ(rig.status().recovery, 0u);
}

}  // namespace
}  // namespace nacelle
