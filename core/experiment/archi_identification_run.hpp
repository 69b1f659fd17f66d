// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An identification run of the simulated ARCHI on virtual time: the controller of nacelle-rt
// drives the plant along an excitation, and the run is recorded as a lab's machine records it,
// at the full control rate: the encoders' readings and the commanded drive forces.

#include "control/archi_controller.hpp"
#include "identification/archi_excitation.hpp"
#include "identification/archi_identification.hpp"
#include "plant/archi_plant.hpp"

namespace nacelle::experiment {

struct ArchiIdentificationRun {
  identification::ArchiRecording recording;
  bool plant_healthy = true;
  double max_tracking_error = 0.0;  ///< m, the controller's largest |x_d − x̂| in x or y
};

/// Runs `excitation` from rest at its start pose with `strategy` spreading the forces.
ArchiIdentificationRun runArchiExcitation(const archi::ArchiModel& nominal,
                                          const control::ArchiControlSettings& control,
                                          const plant::ArchiPlantSettings& plant,
                                          const identification::ArchiExcitation& excitation,
                                          distribution::Strategy strategy);

}  // namespace nacelle::experiment
