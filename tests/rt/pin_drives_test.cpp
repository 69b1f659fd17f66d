// SPDX-License-Identifier: GPL-3.0-or-later
// The drives on pins (HAL's, in the nacelle component) in nacelle-rt's machine, on virtual time
// over plain memory: calibration turns board units into Nacelle's, commands and enables go out,
// and the machine runs on them as on the simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "drives/hal_drives.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle {
namespace {

/// A board's pins, each a pointer to its value as HAL keeps them.
struct Board {
  volatile double command[4] = {}, position[4] = {}, velocity[4] = {};
  volatile bool enable[4] = {}, ready[4] = {}, fault[4] = {};
  volatile double *command_pin[4], *position_pin[4], *velocity_pin[4];
  volatile bool *enable_pin[4], *ready_pin[4], *fault_pin[4];
  std::array<drives::AmplifierPins, 4> pins() {
    std::array<drives::AmplifierPins, 4> p{};
    for (int i = 0; i < 4; ++i) {
      command_pin[i] = &command[i];
      position_pin[i] = &position[i];
      velocity_pin[i] = &velocity[i];
      enable_pin[i] = &enable[i];
      ready_pin[i] = &ready[i];
      fault_pin[i] = &fault[i];
      p[i] = {&command_pin[i], &position_pin[i], &velocity_pin[i],
              &enable_pin[i],  &ready_pin[i],    &fault_pin[i]};
    }
    return p;
  }
};

TEST(PinDrives, CalibrationTurnsBoardUnitsIntoNacellesAndBack) {
  Board board;
  std::array<drives::AmplifierCalibration, 4> c{};
  c[1] = {-0.001, 2.0, 0.5, 0.0};  // mm reversed from 2 m; 0.5 V per N
  drives::PinArchiDrives drives(board.pins(), c, 0.0005);
  board.position[1] = 300.0;
  board.velocity[1] = -100.0;
  board.ready[2] = true;
  board.fault[3] = true;
  const drives::DriveReadout r = drives.read();
  EXPECT_DOUBLE_EQ(r.position[1], 1.7);
  EXPECT_DOUBLE_EQ(r.velocity[1], 0.1);
  EXPECT_EQ(r.ready, 1u << 2);
  EXPECT_EQ(r.faulted, 1u << 3);
  drives.write(archi::DriveVector(1.0, 10.0, 0.0, 0.0), true);
  EXPECT_DOUBLE_EQ(board.command[1], 5.0);
  EXPECT_TRUE(board.enable[0] && board.enable[3]);
  drives.write(archi::DriveVector(1.0, 10.0, 0.0, 0.0), false);
  EXPECT_EQ(board.command[1], 0.0) << "no command without the enable";
  EXPECT_FALSE(board.enable[1]);
}

// The HAL parameters (setp nacelle.drive.N.position-scale …) reach the drives, but only while
// the drives are off: a scale changed under a moving robot would make its position jump.
TEST(PinDrives, ACalibrationSetWhileEnabledWaitsForTheDrivesToBeOff) {
  Board board;
  drives::PinArchiDrives drives(board.pins(), {}, 0.0005);
  board.position[0] = 1000.0;
  drives.write(archi::DriveVector::Zero(), true);
  drives.amplifiers().requestCalibration(0, 0.001, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(drives.read().position[0], 1000.0) << "not while enabled";
  drives.write(archi::DriveVector(3.0, 0, 0, 0), true);
  EXPECT_DOUBLE_EQ(board.command[0], 3.0);
  drives.write(archi::DriveVector::Zero(), false);
  EXPECT_DOUBLE_EQ(drives.read().position[0], 1.5) << "mm from 0.5 m, once off";
  drives.write(archi::DriveVector(3.0, 0, 0, 0), true);
  EXPECT_DOUBLE_EQ(board.command[0], 6.0);
  // Nonsense is ignored: the last good calibration stays.
  drives.write(archi::DriveVector::Zero(), false);
  drives.amplifiers().requestCalibration(0, 0.0, 0.0, 1.0);
  drives.amplifiers().requestCalibration(0, std::nan(""), 0.0, 1.0);
  EXPECT_DOUBLE_EQ(drives.read().position[0], 1.5);
}

TEST(PinDrives, AFaultResetIsAPulseOfTwentyMillisecondsAndNeedsItsPins) {
  Board board;
  drives::PinArchiDrives without(board.pins(), {}, 0.0005);
  EXPECT_FALSE(without.pulseFaultReset()) << "no fault-reset pins: nothing to pulse";
  volatile bool reset[4] = {};
  volatile bool* reset_pin[4];
  std::array<drives::AmplifierPins, 4> pins = board.pins();
  for (int i = 0; i < 4; ++i) {
    reset_pin[i] = &reset[i];
    pins[static_cast<std::size_t>(i)].fault_reset = &reset_pin[i];
  }
  drives::PinArchiDrives drives(pins, {}, 0.0005);
  ASSERT_TRUE(drives.pulseFaultReset());
  int high = 0;
  for (int cycle = 0; cycle < 100; ++cycle) {
    // Pulsing exactly until a write has taken the outputs back to FALSE: a reset that
    // answers once this is false answers with the pins low (it once answered while high).
    EXPECT_EQ(drives.faultResetPulsing(), cycle <= 40) << "before write " << cycle;
    drives.write(archi::DriveVector::Zero(), false);
    high += reset[3] ? 1 : 0;
    EXPECT_EQ(drives.faultResetPulsing(), static_cast<bool>(reset[3])) << "after " << cycle;
  }
  EXPECT_EQ(high, 40) << "20 ms at 2 kHz";
  EXPECT_FALSE(reset[0]);
}

TEST(PinDrives, APinMovedOntoASignalIsFollowed) {
  // HAL's `net` moves a pin onto its signal's storage after the component was built.
  Board board;
  drives::PinArchiDrives drives(board.pins(), {}, 0.0005);
  volatile double signal = 1.25;
  board.position_pin[2] = &signal;
  EXPECT_DOUBLE_EQ(drives.read().position[2], 1.25);
}

TEST(PinDrives, TheMachineStartsOnPinsThatHoldThePapersStart) {
  const config::ArchiConfig config = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  drives::SimulatedArchiDrives plant(config.model, config.plant, 1.0 / config.control.rate,
                                     archi::Pose(0.95, -0.5, std::numbers::pi / 2));
  Board board;
  const drives::DriveReadout start = plant.read();
  for (int i = 0; i < 4; ++i) {
    board.position[i] = start.position[i];
    board.ready[i] = true;
  }
  drives::PinArchiDrives drives(board.pins(), {}, 1.0 / config.control.rate);
  auto segment = std::make_unique<link::Segment>();
  machine::ArchiMachine machine(config, machine::MachineSettings{}, *segment, drives);
  machine.setEstopChain(true);
  machine.cycle(1'000'000'000, machine::CycleTiming{});
  link::Status s;
  segment->status.read(s);
  EXPECT_EQ(s.state, link::MachineState::kDisabled) << s.fault;
  EXPECT_NEAR(s.pose[0], 0.95, 1e-3);
}

}  // namespace
}  // namespace nacelle
