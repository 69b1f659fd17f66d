// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's four drives and DexTAR's two motors on pins (LinuxCNC HAL's, in the nacelle
// component): whatever board the lab has, its driver's pins are wired to these in a .hal
// file. The robot lives on the other side: no simulation here. RT thread.

#include "drives/drive_interface.hpp"
#include "drives/motor_interface.hpp"
#include "drives/pin_amplifiers.hpp"

namespace nacelle::drives {

class PinArchiDrives final : public DriveInterface {
 public:
  PinArchiDrives(const std::array<AmplifierPins, 4>& pins,
                 const std::array<AmplifierCalibration, 4>& calibration, double period)
      : amplifiers_(pins, calibration, period) {}

  DriveReadout read() override {
    DriveReadout r;
    amplifiers_.read(r.position.data(), r.velocity.data(), r.ready, r.faulted);
    return r;
  }
  void write(const archi::DriveVector& force, bool enabled) override {
    amplifiers_.write(force.data(), enabled);
  }
  bool pulseFaultReset() noexcept override { return amplifiers_.pulseFaultReset(); }
  PinAmplifiers<4>& amplifiers() { return amplifiers_; }

 private:
  PinAmplifiers<4> amplifiers_;
};

class PinDextarMotors final : public MotorInterface {
 public:
  PinDextarMotors(const std::array<AmplifierPins, 2>& pins,
                  const std::array<AmplifierCalibration, 2>& calibration, double period)
      : amplifiers_(pins, calibration, period) {}

  MotorReadout read() override {
    MotorReadout r;
    double velocity[2];
    amplifiers_.read(r.position.data(), velocity, r.ready, r.faulted);
    return r;
  }
  void write(const five_bar::Joints& torque, bool enabled) override {
    amplifiers_.write(torque.data(), enabled);
  }
  bool pulseFaultReset() noexcept override { return amplifiers_.pulseFaultReset(); }
  PinAmplifiers<2>& amplifiers() { return amplifiers_; }

 private:
  PinAmplifiers<2> amplifiers_;
};

}  // namespace nacelle::drives
