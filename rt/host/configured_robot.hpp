// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the setups of Nacelle's own robots do alike with a configuration of Nacelle's shape (its
// control: and hardware: sections): the loop's rate and gains, the hardware, the simulated
// start, the machine on pins and the simulated actuators at the start.

#include <algorithm>
#include <array>
#include <memory>
#include <utility>

#include "drives/pin_amplifiers.hpp"
#include "host/hosted_robot_machine.hpp"
#include "host/robot_module.hpp"

namespace nacelle::host {

template <class Config, class Start>
class ConfiguredRobot : public RobotSetup {
 public:
  ConfiguredRobot(Config config, const Start& start) : config_(std::move(config)), start_(start) {}

  double rate() const noexcept override { return config_.control.rate; }
  void setRate(double hz) noexcept override { config_.control.rate = hz; }
  double naturalFrequency() const noexcept override { return config_.control.natural_frequency; }
  const config::DriveSetup& hardware() const noexcept override { return config_.hardware; }

 protected:
  /// `Machine` (with `settings`) on the pin drives `PinDrives` of `N` amplifiers.
  template <class Machine, class PinDrives, std::size_t N, class Settings>
  std::unique_ptr<HostedMachine> machineOnPins(
      link::Segment& segment, std::span<const drives::AmplifierPins> pins,
      std::span<const drives::AmplifierCalibration> calibration, double period,
      const Settings& settings) const {
    std::array<drives::AmplifierPins, N> p{};
    std::array<drives::AmplifierCalibration, N> c{};
    std::copy_n(pins.begin(), N, p.begin());
    std::copy_n(calibration.begin(), N, c.begin());
    return std::make_unique<HostedRobotMachine<Machine, PinDrives>>(
        config_, settings, segment, std::make_unique<PinDrives>(p, c, period));
  }

  /// The simulated `Actuators` started at the start; null if they cannot start there.
  template <class Actuators>
  std::unique_ptr<SimulatedActuators> actuatorsAtStart(double period) const {
    auto actuators = std::make_unique<Actuators>(config_, period);
    if (!actuators->start(start_)) return nullptr;
    return actuators;
  }

  Config config_;
  Start start_;
};

}  // namespace nacelle::host
