// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/archi_identification_run.hpp"

#include <cmath>

namespace nacelle::experiment {

ArchiIdentificationRun runArchiExcitation(const archi::ArchiModel& nominal,
                                          const control::ArchiControlSettings& control,
                                          const plant::ArchiPlantSettings& plant_settings,
                                          const identification::ArchiExcitation& excitation,
                                          distribution::Strategy strategy) {
  ArchiIdentificationRun run;
  const double period = 1.0 / control.rate;
  plant::ArchiPlant plant(nominal, plant_settings, period);
  control::ArchiController controller(nominal, control);
  controller.selectStrategy(strategy, 0.0);
  controller.setAppliedStrategiesOnly(true);
  identification::ArchiRecording& r = run.recording;
  r.period = period;
  if (!plant.reset(excitation.start) || !controller.reset(plant.feedback().position)) {
    run.plant_healthy = false;
    return run;
  }
  const auto cycles = static_cast<std::size_t>(std::ceil(excitation.duration() / period)) + 1;
  r.time.reserve(cycles);
  r.position.reserve(cycles);
  r.force.reserve(cycles);
  for (std::size_t n = 0; n < cycles; ++n) {
    // As in runArchiMove: the cycle at t reads, computes and commands; the plant then moves
    // for one period under that command.
    const double t = static_cast<double>(n) * period;
    const plant::DriveFeedback feedback = plant.feedback();
    const control::ControlOutput& out =
        controller.step(feedback.position, feedback.velocity, excitation.at(t));
    r.time.push_back(t);
    r.position.push_back(feedback.position);
    r.force.push_back(out.applied);
    run.max_tracking_error =
        std::max(run.max_tracking_error, out.error.head<2>().cwiseAbs().maxCoeff());
    if (!plant.step(out.applied)) {
      run.plant_healthy = false;
      break;
    }
  }
  return run;
}

}  // namespace nacelle::experiment
