// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What nacelle-rt needs of DexTAR's two motors: read angles and speeds, write torque commands
// or switch the amplifiers off. The simulated five-bar is one implementation. RT thread:
// implementations must not allocate, lock or block.

#include <cstdint>

#include "drives/actuator_interface.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::drives {

/// Bit i of a motor mask is motor i + 1.
inline constexpr std::uint32_t kAllMotors = 3u;

struct MotorReadout {
  five_bar::Joints position = five_bar::Joints::Zero();  ///< rad, from the encoders
  bool ok = true;  ///< false: the motors as a whole report a fault (a simulation gone wrong)
  /// Amplifiers that report ready; a backend without the signal reports both.
  std::uint32_t ready = kAllMotors;
  std::uint32_t faulted = 0;  ///< amplifiers that report a fault
  /// Hardware limit switches that are open (bit i: drive i + 1) at the min end and the max
  /// end of their travel; a backend without switches reports none.
  std::uint32_t limit_min_open = 0, limit_max_open = 0;
  std::uint32_t home_switch = 0;  ///< home switches pressed (bit i: motor i + 1)
  /// Encoders whose armed index pulse came since the last read (bit i: motor i + 1): their
  /// count restarted from zero there, so `position` jumped and reads from the index on, and
  /// `index_position` is what the index itself reads (rad) in the new count.
  std::uint32_t index_fired = 0;
  five_bar::Joints index_position = five_bar::Joints::Zero();
};

/// Writes torque commands (N·m), reads the motors' angles (rad).
class MotorInterface : public ActuatorInterface<MotorReadout, five_bar::Joints> {
 public:
  /// Where the platform really is, if the implementation knows (a simulation does, a robot
  /// does not): for drawing beside the estimate, never for control.
  virtual bool truePlatform(five_bar::Point& /*platform*/) const { return false; }
  /// Arms motor `motor`'s (0-based) encoder index: its count restarts at the next index pulse
  /// (LinuxCNC's index-enable). False if the motor has no index.
  virtual bool armIndex(int /*motor*/) { return false; }
};

}  // namespace nacelle::drives
