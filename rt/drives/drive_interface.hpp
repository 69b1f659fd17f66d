// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What nacelle-rt needs of ARCHI's drives: read positions and velocities and each amplifier's
// ready and fault signals, write force commands and the amplifiers' enables. The simulated plant
// is one implementation, HAL pins (a board's driver on the other side) another. RT thread:
// implementations must not allocate, lock or block.

#include <cstdint>

#include "drives/actuator_interface.hpp"
#include "robots/archi/archi_types.hpp"

namespace nacelle::drives {

/// Bit i of a drive mask is drive i + 1.
inline constexpr std::uint32_t kAllDrives = 0xFu;
static_assert(archi::DriveVector::RowsAtCompileTime == 4);

struct DriveReadout {
  archi::DriveVector position = archi::DriveVector::Zero();  ///< m
  archi::DriveVector velocity = archi::DriveVector::Zero();  ///< m/s
  bool ok = true;  ///< false: the drives as a whole report a fault (a simulation gone wrong)
  /// Amplifiers that report ready (enabled and following commands). A backend without the
  /// signal reports all.
  std::uint32_t ready = kAllDrives;
  std::uint32_t faulted = 0;  ///< amplifiers that report a fault
  /// Hardware limit switches that are open (bit i: drive i + 1) at the min end and the max
  /// end of their travel; a backend without switches reports none.
  std::uint32_t limit_min_open = 0, limit_max_open = 0;
};

/// Writes force commands (N), reads positions (m) and velocities (m/s).
class DriveInterface : public ActuatorInterface<DriveReadout, archi::DriveVector> {};

}  // namespace nacelle::drives
