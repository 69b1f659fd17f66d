// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt's DexTAR machine on virtual time: the crossing preset from either assembly mode,
// stops during a crossing, moves that start inside the singular zone, the watchdog, e-stop.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "link/command_names.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle::machine {
namespace {

using link::CommandType;
using link::MachineState;
using link::RejectReason;
using link::ReplyStatus;
using testing::command;
using testing::DextarRig;
using testing::moveTo;

link::Command crossingPreset() {
  return link::presetCommand("dextar-crossing");
}

/// True δ of the simulated robot (its sign the true assembly mode).
double trueDelta(const DextarRig& rig) {
  const plant::FiveBarPlant& p = rig.drives_.plant();
  return p.kinematics().delta(p.state().x, p.state().q);
}

/// Enabled, then the crossing started and run for `cycles`.
void startCrossing(DextarRig& rig, int cycles) {
  rig.run(2);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  ASSERT_EQ(rig.request(crossingPreset()).status, ReplyStatus::kAccepted);
  rig.run(cycles);
}

TEST(DextarMachine, CrossingReturnsToItsStartInTheStartingMode) {
  DextarRig rig;
  startCrossing(rig, 0);
  ASSERT_TRUE(rig.runUntil(MachineState::kMoving, 5));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 1500));
  const link::Status s = rig.status();
  EXPECT_EQ(s.last_motion_result, 1u) << s.fault;
  EXPECT_EQ(rig.lastRecord().assembly_mode, 1);
  EXPECT_GT(trueDelta(rig), 0.9);
  EXPECT_NEAR(s.pose[1], 0.15, 1e-3);
}

TEST(DextarMachine, AfterAStopBetweenTheCrossingsThePresetCrossesBackOnce) {
  DextarRig rig;
  startCrossing(rig, 400);  // at Pf, in assembly mode −1
  rig.request(command(CommandType::kAbort));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 500));
  ASSERT_EQ(rig.lastRecord().assembly_mode, -1);
  ASSERT_LT(trueDelta(rig), -0.5);
  // Ordinary moves stay in this mode's region; the preset takes the robot back.
  EXPECT_EQ(rig.request(moveTo(0.0, 0.14, 0.0, 1.0, 2)).reason, RejectReason::kUnreachable);
  ASSERT_EQ(rig.request(crossingPreset()).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kMoving, 5));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 3000));
  EXPECT_EQ(rig.status().last_motion_result, 1u) << rig.status().fault;
  EXPECT_EQ(rig.lastRecord().assembly_mode, 1);
  EXPECT_GT(trueDelta(rig), 0.9);
  EXPECT_NEAR(rig.status().pose[1], 0.15, 1e-3);
}

TEST(DextarMachine, AfterAStopInsideTheZoneTheRobotMayOnlyLeaveIt) {
  DextarRig rig;
  startCrossing(rig, 480);  // the way back, just before the second crossing
  rig.request(command(CommandType::kAbort));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 500));
  rig.run(300);  // the robot settles on the stop's end, a millimetre or two behind it
  const double held = rig.status().pose[1];
  ASSERT_LT(std::abs(trueDelta(rig)), 0.2) << "the stop must end inside the zone for this test";
  // Towards the singularity: refused. Away from it: allowed.
  const link::Reply in = rig.request(moveTo(0.0, held - 0.003, 0.0, 0.5, 2));
  EXPECT_EQ(in.reason, RejectReason::kUnreachable) << in.text;
  const link::Reply out = rig.request(moveTo(0.0, held + 0.02, 0.0, 0.5, 2));
  EXPECT_EQ(out.status, ReplyStatus::kAccepted) << out.text;
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 1000));
  EXPECT_NEAR(rig.status().pose[1], held + 0.02, 1e-3);
}

TEST(DextarMachine, APressWhileAJogStopsAtTheZoneSaysTheZoneNotTheStopping) {
  // The operator holds "y −" into the singular zone: the jog stops by itself before it. A
  // press while that stop still runs used to be refused "cannot jog while stopping"; the true
  // reason is the zone.
  DextarRig rig;
  rig.run(2);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  link::Command jog = command(CommandType::kJog);
  jog.axis = 1;
  jog.velocity = -0.1;
  ASSERT_EQ(rig.request(jog).status, ReplyStatus::kAccepted);
  link::Command refresh = jog;
  refresh.flags = link::kJogContinue;
  bool stopping = false;
  for (int i = 0; i < 3000 && !stopping; ++i) {
    if (i % 50 == 0) rig.send(refresh);  // the dead-man refresh of a held button
    rig.run();
    stopping = rig.status().state == MachineState::kStopping;
  }
  ASSERT_TRUE(stopping) << "the jog must stop by itself before the zone";
  const link::Reply press = rig.request(jog);
  EXPECT_EQ(press.reason, RejectReason::kUnreachable) << press.text;
  EXPECT_NE(std::string(press.text).find("singular zone"), std::string::npos) << press.text;
  EXPECT_EQ(std::string(press.text).find("cannot jog while"), std::string::npos) << press.text;
  // Once stopped, a press further down is refused up front for the zone too.
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 2000));
  const link::Reply again = rig.request(jog);
  EXPECT_EQ(again.reason, RejectReason::kUnreachable) << again.text;
}

TEST(DextarMachine, SilentOwnerDuringTheCrossingEndsInAControlledStop) {
  DextarRig rig;
  startCrossing(rig, 100);
  rig.silent = true;  // the client stops heartbeating: killed
  ASSERT_TRUE(rig.runUntil(MachineState::kStopping, 400));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 500));
  EXPECT_EQ(rig.status().last_motion_result, 2u);  // stopped, not faulted
  EXPECT_STREQ(rig.status().fault, "");
}

TEST(DextarMachine, EstopInTheSingularZoneStopsAndDisables) {
  DextarRig rig;
  startCrossing(rig, 300);  // at the first crossing
  const link::Reply r = rig.request(command(CommandType::kEstop));
  EXPECT_EQ(r.status, ReplyStatus::kAccepted);
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop);
  for (int i = 0; i < 200 && !rig.machine_.drivesOff(); ++i) rig.run();
  ASSERT_TRUE(rig.machine_.drivesOff());
  EXPECT_EQ(rig.machine_.state(), MachineState::kEstop) << "latched";
  EXPECT_STREQ(rig.status().fault, "");
  // Disabled: the torques are zero.
  link::TelemetrySample s;
  link::RingReader<link::BroadcastRing<link::TelemetrySample, link::kTelemetrySlots>,
                   link::TelemetrySample>
      reader(rig.segment_->telemetry, false);
  rig.run(3);
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(rig.record(s).applied[0], 0.0);
  EXPECT_EQ(rig.record(s).applied[1], 0.0);
}

TEST(DextarMachine, TheTelemetryCarriesTheSimulatedPlatformBesideTheEstimate) {
  // nacelle-rt runs the configuration's compliant loop; the estimate (nominal forward
  // kinematics) and the plant's platform part near the singular line, and the telemetry says
  // both so the console can draw them.
  DextarRig rig;
  ASSERT_TRUE(rig.drives_.plant().compliant());
  link::RingReader<link::BroadcastRing<link::TelemetrySample, link::kTelemetrySlots>,
                   link::TelemetrySample>
      reader(rig.segment_->telemetry, false);
  startCrossing(rig, 0);
  double widest_mm = 0.0;
  int samples = 0;
  link::TelemetrySample sample;
  telemetry::DextarRecord s;
  for (int n = 0; n < 1200; ++n) {
    rig.run();
    while (reader.next(sample)) {
      s = rig.record(sample);
      ASSERT_TRUE(s.knowsTruth());
      widest_mm = std::max(widest_mm, 1e3 * std::hypot(s.x_true[0] - s.x[0], s.x_true[1] - s.x[1]));
      ++samples;
    }
  }
  ASSERT_GT(samples, 1000);
  EXPECT_GT(widest_mm, 1.0);   // millimetres apart near the line
  EXPECT_LT(widest_mm, 20.0);  // never the mirror mode
  // Back at rest they agree again to the chains' deflection.
  EXPECT_LT(1e3 * std::hypot(s.x_true[0] - s.x[0], s.x_true[1] - s.x[1]), 0.1);
  const five_bar::Point truth = rig.drives_.plant().state().x;
  EXPECT_LT((truth - five_bar::Point(s.x_true[0], s.x_true[1])).norm(), 0.01);
}

/// The simulated motors with an amplifier fault the test can raise, as a bus would report it.
class FaultInjectingMotors final : public drives::MotorInterface {
 public:
  FaultInjectingMotors(const five_bar::FiveBarModel& model,
                       const plant::FiveBarPlantParameters& parameters, double period,
                       const five_bar::Point& start)
      : inner_(model, parameters, period, start) {}
  drives::MotorReadout read() override {
    drives::MotorReadout r = inner_.read();
    r.ok = r.ok && !fault;
    return r;
  }
  void write(const five_bar::Joints& torque, bool enabled) override {
    inner_.write(torque, enabled);
  }
  const plant::FiveBarPlant& plant() const { return inner_.plant(); }
  bool fault = false;

 private:
  drives::SimulatedDextarMotors inner_;
};

TEST(DextarMachine, AResetAfterAFaultKeepsTheTrackedAssemblyMode) {
  // The encoders cannot tell the modes apart: after a fault in mode −1 the re-initialised
  // estimate must stay in mode −1, not jump to the mirror point of the same motor angles.
  testing::BasicMachineRig<config::DextarConfig, FaultInjectingMotors, DextarMachine,
                           DextarMachineSettings, five_bar::Point>
      rig(config::loadDextarConfig(config::defaultRobotConfig("dextar")),
          five_bar::Point(0.0, 0.15));
  rig.run(2);
  rig.request(command(CommandType::kEnable));
  rig.request(crossingPreset());
  rig.run(400);  // at Pf, mode −1
  rig.request(command(CommandType::kAbort));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 500));
  ASSERT_EQ(rig.lastRecord().assembly_mode, -1);
  rig.drives_.fault = true;
  rig.run(2);
  ASSERT_EQ(rig.machine_.state(), MachineState::kFault);
  EXPECT_NE(std::string(rig.status().fault).find("motors report a fault"), std::string::npos)
      << rig.status().fault;
  rig.drives_.fault = false;
  rig.run(200);
  rig.request(command(CommandType::kReset));
  rig.run(5);
  EXPECT_EQ(rig.machine_.state(), MachineState::kDisabled);
  EXPECT_EQ(rig.lastRecord().assembly_mode, -1);
  const plant::FiveBarPlant& p = rig.drives_.plant();
  EXPECT_LT(p.kinematics().delta(p.state().x, p.state().q), 0.0);
  EXPECT_LT(std::abs(rig.status().pose[1] - p.state().x.y()), 1e-3);
  // And the way back from there is the one-crossing preset.
  rig.request(command(CommandType::kEnable));
  ASSERT_EQ(rig.request(crossingPreset()).status, ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(MachineState::kMoving, 5));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 3000));
  EXPECT_EQ(rig.lastRecord().assembly_mode, 1);
  EXPECT_GT(p.kinematics().delta(p.state().x, p.state().q), 0.9);
}

// A move's check (reach, zone, Type 1, torque at ~420 instants) took a quarter of the 1 ms cycle
// that received it, several times that on a slow host: it runs a slice per cycle now, and the
// reply waits for its verdict.
TEST(DextarMachine, AMoveIsCheckedOverSeveralCyclesAndItsReplyWaitsForTheVerdict) {
  DextarRig rig;
  rig.run(2);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  const std::uint64_t id = rig.send(moveTo(0.02, 0.13, 0.0, 0.5));
  rig.run(1);
  link::Reply r;
  int cycles = 1;
  bool replied = false;
  for (; cycles < 100 && !replied; ++cycles) {
    while (rig.segment_->clients[DextarRig::kClient].replies.pop(r))
      if (r.command_id == id) replied = true;
    if (!replied) {
      EXPECT_EQ(rig.status().state, MachineState::kEnabled) << "nothing moves before its verdict";
      rig.run(1);
    }
  }
  ASSERT_TRUE(replied);
  EXPECT_EQ(r.status, ReplyStatus::kAccepted) << r.text;
  EXPECT_GE(cycles, 5) << "checked in slices, not in the cycle that received it";
  EXPECT_TRUE(rig.runUntil(MachineState::kMoving, 2));
  // Another move while one is checked is refused; a refusal still says why and when.
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 2000));
  rig.send(moveTo(0.0, 0.15, 0.0, 0.5));
  const link::Reply second = rig.request(moveTo(0.0, 0.15, 0.0, 0.5));
  EXPECT_EQ(second.status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(second.text).find("is being checked"), std::string::npos) << second.text;
  ASSERT_TRUE(rig.runUntil(MachineState::kMoving, 100));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 2000));
  const link::Reply far = rig.request(moveTo(0.5, 0.5, 0.0, 1.0));
  EXPECT_EQ(far.status, ReplyStatus::kRejected);
  EXPECT_EQ(far.reason, RejectReason::kUnreachable);
  EXPECT_NE(std::string(far.text).find("out of reach"), std::string::npos) << far.text;
}

TEST(DextarMachine, AMoveBeingCheckedIsCancelledByAnEstopAndNeverStarts) {
  DextarRig rig;
  rig.run(2);
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  const std::uint64_t id = rig.send(moveTo(0.02, 0.13, 0.0, 0.5));
  rig.run(2);
  rig.pressEstopWord();
  const std::optional<link::Reply> r = rig.reply(id, 50);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, ReplyStatus::kRejected);
  EXPECT_NE(std::string(r->text).find("cancelled before it started"), std::string::npos) << r->text;
  rig.run(200);
  EXPECT_EQ(rig.status().state, MachineState::kEstop);
  EXPECT_NE(rig.status().motion, link::MotionKind::kTrajectory) << "it never started";
}

TEST(DextarMachine, ArchiOnlyCommandsAreRefusedAsUnsupported) {
  DextarRig rig;
  rig.run(2);
  EXPECT_EQ(rig.request(link::settingsCommand({{"strategy", 1}})).reason,
            RejectReason::kUnsupported);
  EXPECT_EQ(rig.request(link::experimentCommand("strategy-comparison", "archi-paper")).reason,
            RejectReason::kUnsupported);
  rig.request(command(CommandType::kEnable));
  const link::Reply archi_preset = rig.request(link::presetCommand("archi-paper"));
  EXPECT_EQ(archi_preset.reason, RejectReason::kOutOfRange);
  EXPECT_NE(std::string(archi_preset.text).find("DexTAR has dextar-crossing"), std::string::npos)
      << archi_preset.text;
}

}  // namespace
}  // namespace nacelle::machine
