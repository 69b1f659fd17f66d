// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one contract nacelle-rt has with a robot's actuators, whatever they move: read this
// cycle's feedback, write this cycle's effort commands with the amplifiers' enable, pulse the
// amplifiers' fault resets. ARCHI's linear drives (DriveInterface: N, m) and DexTAR's rotary
// motors (MotorInterface: N·m, rad) are this contract over their own units and readouts, so a
// backend or a machine written against one reads the same against the other. RT thread:
// implementations must not allocate, lock or block.

namespace nacelle::drives {

template <class Readout, class Effort>
class ActuatorInterface {
 public:
  using ReadoutType = Readout;
  using EffortType = Effort;

  virtual ~ActuatorInterface() = default;
  /// Feedback for this cycle.
  virtual Readout read() = 0;
  /// Effort commands for this cycle and the amplifiers' enable; with `enabled` false the
  /// amplifiers produce none.
  virtual void write(const Effort& effort, bool enabled) = 0;
  /// Starts a pulse on the amplifiers' fault-reset outputs (over the next writes); false if
  /// these actuators have none, so that a fault clears at the amplifier itself or not at all.
  virtual bool pulseFaultReset() noexcept { return false; }
  /// A fault-reset pulse is under way: its outputs were last written TRUE, or will be.
  virtual bool faultResetPulsing() const noexcept { return false; }
  /// Bit i: actuator i + 1's position calibration was changed since start (0 for actuators
  /// without one).
  virtual std::uint32_t recalibrated() const noexcept { return 0; }
};

}  // namespace nacelle::drives
