// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a simulated lab has for switch homing beside the five-bar itself: the switches, the
// encoders' index marks and where the incremental encoders powered up. The drives that read
// the simulated motors use it; the robot config's simulation: section fills it.

#include <array>

namespace nacelle::plant {

/// A lab's switch-homing hardware, simulated (simulation.home_switch_at, index_at,
/// encoder_shift): a home switch per motor, pressed from a true angle on (a cam); an index mark
/// every turn from a true angle on, which, armed, restarts the count at zero as hostmot2's
/// encoder does; incremental encoders that powered up reading `encoder_shift` off the truth.
struct SimulatedHoming {
  bool switches = false;
  std::array<double, 2> switch_at{};  ///< rad, true angles
  bool index = false;
  std::array<double, 2> index_at{};       ///< rad, true angles, every turn
  std::array<double, 2> encoder_shift{};  ///< rad
};

}  // namespace nacelle::plant
