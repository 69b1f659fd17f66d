// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot module's HostedMachine: its machine and the drives it owns, in that order of
// destruction (the machine first: it holds a reference to the drives).

#include <memory>

#include "host/robot_module.hpp"

namespace nacelle::host {

/// What every robot's machine takes from its configuration's hardware: section before its
/// first cycle. Only a robot whose motors move alone has switch homing in its configuration.
inline void applyHardwareSetup(machine::MachineBase& machine, const config::DriveSetup& hardware) {
  machine.setCommissioning(hardware.commissioning);
  if (hardware.reference_homing)
    machine.requireHoming(hardware.switch_homing ? link::HomingMethod::kSwitches
                                                 : link::HomingMethod::kReferencePose);
}

template <class Machine, class Drives>
class HostedRobotMachine final : public HostedMachine {
 public:
  template <class Config, class Settings>
  HostedRobotMachine(const Config& config, const Settings& settings, link::Segment& segment,
                     std::unique_ptr<Drives> drives)
      : drives_(std::move(drives)), machine_(config, settings, segment, *drives_) {
    applyHardwareSetup(machine_, config.hardware);
  }

  machine::MachineBase& machine() noexcept override { return machine_; }

  bool requestCalibration(int i, const drives::AmplifierCalibration& c) noexcept override {
    if constexpr (requires { drives_->amplifiers(); })
      return drives_->amplifiers().requestCalibration(i, c.position_scale, c.position_offset,
                                                      c.command_scale);
    else
      return false;
  }
  drives::AmplifierCalibration requestedCalibration(int i) const noexcept override {
    if constexpr (requires { drives_->amplifiers(); })
      return drives_->amplifiers().requestedCalibration(i);
    else
      return {};
  }

 private:
  std::unique_ptr<Drives> drives_;
  Machine machine_;
};

}  // namespace nacelle::host
