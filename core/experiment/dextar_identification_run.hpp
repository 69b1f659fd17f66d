// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An identification run of the simulated DexTAR on virtual time: the controller of nacelle-rt
// drives the plant along an excitation, and the run is recorded as a lab's machine records it,
// at the full control rate: the encoders' readings and the commanded torques.

#include "control/five_bar_controller.hpp"
#include "identification/five_bar_excitation.hpp"
#include "identification/five_bar_identification.hpp"
#include "plant/five_bar_plant.hpp"

namespace nacelle::experiment {

struct DextarIdentificationRun {
  identification::FiveBarRecording recording;
  bool plant_healthy = true;
  bool mode_kept = true;            ///< the controller's tracked assembly mode never changed
  double max_tracking_error = 0.0;  ///< rad, the largest |q − q_d|
};

/// Runs `excitation` from rest at its start.
DextarIdentificationRun runDextarExcitation(const five_bar::FiveBarModel& model,
                                            const control::FiveBarControlSettings& control,
                                            const plant::FiveBarPlantParameters& plant,
                                            const identification::FiveBarExcitation& excitation);

}  // namespace nacelle::experiment
