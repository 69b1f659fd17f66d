// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The drives as a physical simulation: the plant of core/plant advances one period at every
// write, so the RT loop's clock is the robot's clock.

#include "drives/drive_interface.hpp"
#include "plant/archi_plant.hpp"

namespace nacelle::drives {

class SimulatedArchiDrives final : public DriveInterface {
 public:
  SimulatedArchiDrives(const archi::ArchiModel& nominal, const plant::ArchiPlantSettings& settings,
                       double period, const archi::Pose& start)
      : plant_(nominal, settings, period) {
    plant_.reset(start);
  }

  DriveReadout read() override {
    const plant::DriveFeedback f = plant_.feedback();
    return {f.position, f.velocity, plant_.healthy()};
  }

  void write(const archi::DriveVector& force, bool enabled) override {
    plant_.step(enabled ? force : archi::DriveVector::Zero());
  }

  const plant::ArchiPlant& plant() const { return plant_; }

 private:
  plant::ArchiPlant plant_;
};

}  // namespace nacelle::drives
