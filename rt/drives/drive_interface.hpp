#pragma once
// What nacelle-rt needs of ARCHI's drives: read positions and velocities, write force commands
// or switch the amplifiers off. The simulated plant is one implementation; a fieldbus would be
// another. RT thread: implementations must not allocate, lock or block.

#include "robots/archi/archi_types.hpp"

namespace nacelle::drives {

struct DriveReadout {
  archi::DriveVector position = archi::DriveVector::Zero();  ///< m
  archi::DriveVector velocity = archi::DriveVector::Zero();  ///< m/s
  bool ok = true;  ///< false: the drives report a fault (a bus error, an amplifier trip)
};

class DriveInterface {
 public:
  virtual ~DriveInterface() = default;
  /// Feedback for this cycle.
  virtual DriveReadout read() = 0;
  /// Force commands (N) for this cycle; with `enabled` false the amplifiers produce no force.
  virtual void write(const archi::DriveVector& force, bool enabled) = 0;
};

}  // namespace nacelle::drives
