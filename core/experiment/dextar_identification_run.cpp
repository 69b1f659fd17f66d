// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/dextar_identification_run.hpp"

#include <cmath>

namespace nacelle::experiment {

DextarIdentificationRun runDextarExcitation(const five_bar::FiveBarModel& model,
                                            const control::FiveBarControlSettings& control,
                                            const plant::FiveBarPlantParameters& plant_parameters,
                                            const identification::FiveBarExcitation& excitation) {
  DextarIdentificationRun run;
  const double period = 1.0 / control.rate;
  plant::FiveBarPlant plant(model, plant_parameters, period);
  control::FiveBarController controller(model, control);
  identification::FiveBarRecording& r = run.recording;
  r.period = period;
  five_bar::Joints q;
  if (!plant.reset(excitation.start) || !plant.kinematics().inverse(excitation.start, q)) {
    run.plant_healthy = false;
    return run;
  }
  r.assembly_mode = plant.kinematics().delta(excitation.start, q) >= 0.0 ? 1 : -1;
  if (!controller.reset(plant.measuredAngles(), r.assembly_mode)) {
    run.plant_healthy = false;
    return run;
  }
  const auto cycles = static_cast<std::size_t>(std::ceil(excitation.duration() / period)) + 1;
  r.time.reserve(cycles);
  r.position.reserve(cycles);
  r.torque.reserve(cycles);
  for (std::size_t n = 0; n < cycles; ++n) {
    // As the crossing experiment: the cycle at t reads, computes and commands; the plant then
    // moves for one period under that command.
    const double t = static_cast<double>(n) * period;
    const five_bar::Joints measured = plant.measuredAngles();
    const control::FiveBarControlOutput& out = controller.step(measured, excitation.at(t));
    r.time.push_back(t);
    r.position.push_back(measured);
    r.torque.push_back(out.applied);
    run.max_tracking_error = std::max(run.max_tracking_error, out.error.cwiseAbs().maxCoeff());
    if (out.assembly_mode != r.assembly_mode) run.mode_kept = false;
    if (!out.valid || !plant.step(out.applied)) {
      run.plant_healthy = false;
      break;
    }
  }
  return run;
}

}  // namespace nacelle::experiment
