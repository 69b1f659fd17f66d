// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's four drives and DexTAR's two motors on pins (LinuxCNC HAL's, in the nacelle
// component): whatever board the lab has, its driver's pins are wired to these in a .hal
// file. The robot lives on the other side: no simulation here. RT thread.

#include "drives/drive_interface.hpp"
#include "drives/motor_interface.hpp"
#include "drives/pin_amplifiers.hpp"

namespace nacelle::drives {

/// What both pin backends share: N amplifiers behind the interface's write and fault reset;
/// each robot's backend adds its read (ARCHI's drives report velocity, DexTAR's motors not).
template <class Interface, int N>
class PinActuators : public Interface {
 public:
  PinActuators(const std::array<AmplifierPins, N>& pins,
               const std::array<AmplifierCalibration, N>& calibration, double period)
      : amplifiers_(pins, calibration, period) {}

  void write(const typename Interface::EffortType& effort, bool enabled) override {
    amplifiers_.write(effort.data(), enabled);
  }
  bool pulseFaultReset() noexcept override { return amplifiers_.pulseFaultReset(); }
  bool faultResetPulsing() const noexcept override { return amplifiers_.faultResetPulsing(); }
  std::uint32_t recalibrated() const noexcept override { return amplifiers_.recalibrated(); }
  PinAmplifiers<N>& amplifiers() { return amplifiers_; }

 protected:
  PinAmplifiers<N> amplifiers_;
};

class PinArchiDrives final : public PinActuators<DriveInterface, 4> {
 public:
  using PinActuators::PinActuators;

  DriveReadout read() override {
    DriveReadout r;
    amplifiers_.read(r.position.data(), r.velocity.data(), r.ready, r.faulted, r.limit_min_open,
                     r.limit_max_open);
    return r;
  }
};

class PinDextarMotors final : public PinActuators<MotorInterface, 2> {
 public:
  using PinActuators::PinActuators;

  MotorReadout read() override {
    MotorReadout r;
    double velocity[2];
    amplifiers_.read(r.position.data(), velocity, r.ready, r.faulted, r.limit_min_open,
                     r.limit_max_open);
    r.home_switch = amplifiers_.homeSwitches();
    r.index_fired = amplifiers_.indexFired();
    for (int i = 0; i < 2; ++i) r.index_position[i] = amplifiers_.indexPosition(i);
    return r;
  }
  bool armIndex(int motor) override { return amplifiers_.armIndex(motor); }
};

}  // namespace nacelle::drives
