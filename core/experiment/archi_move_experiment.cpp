// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/archi_move_experiment.hpp"

#include <cmath>

#include "distribution/force_figures.hpp"
#include "units/angles.hpp"

namespace nacelle::experiment {
namespace {
constexpr double kGravity = 9.80665;
}

MoveRun runArchiMove(const archi::ArchiModel& nominal, const control::ArchiControlSettings& control,
                     const plant::ArchiPlantSettings& plant, const trajectory::CartesianMove& move,
                     const MoveExperimentSettings& settings) {
  MoveRun run;
  runArchiMove(nominal, control, plant, move, settings, run);
  return run;
}

void runArchiMove(const archi::ArchiModel& nominal, const control::ArchiControlSettings& control,
                  const plant::ArchiPlantSettings& plant_settings,
                  const trajectory::CartesianMove& move, const MoveExperimentSettings& settings,
                  MoveRun& run) {
  const double period = 1.0 / control.rate;
  plant::ArchiPlant plant(nominal, plant_settings, period);
  control::ArchiController controller(nominal, control);
  controller.selectStrategy(settings.strategy, 0.0);
  controller.setAppliedStrategiesOnly(!settings.all_strategies);
  run.samples.clear();
  if (!plant.reset(move.from()) || !controller.reset(plant.feedback().position)) {
    run.summary = MoveSummary{};
    run.summary.plant_healthy = false;
    return;
  }

  const int cycles = static_cast<int>(std::ceil((move.duration() + settings.settle_time) / period));
  run.samples.reserve(static_cast<std::size_t>(cycles));
  for (int n = 0; n < cycles; ++n) {
    // The cycle at time t reads the drives, computes and commands; the plant then moves for
    // one period under that command.
    const double t = n * period;
    const trajectory::CartesianSetpoint setpoint = move.at(t);
    const plant::DriveFeedback feedback = plant.feedback();
    const control::ControlOutput& out =
        controller.step(feedback.position, feedback.velocity, setpoint);

    MoveSample s;
    s.time = t;
    s.desired = setpoint.pose;
    s.estimate = out.estimate.pose;
    s.actual = plant.truePose();
    s.error = out.error;
    s.velocity = plant.trueVelocity();
    s.acceleration = plant.trueAcceleration();
    s.applied = out.applied;
    s.drive_speed = plant.trueDriveVelocities();
    for (int k = 0; k < distribution::kStrategyCount; ++k)
      s.strategy_forces[static_cast<std::size_t>(k)] =
          out.strategies[static_cast<std::size_t>(k)].forces;
    s.lambda = out.applied_lambda;
    s.null_projection = out.applied_lambda * out.null_direction;
    run.samples.push_back(s);

    if (!plant.step(out.applied)) break;
  }
  run.summary = summarise(run.samples);
  run.summary.plant_healthy = plant.healthy();
}

MoveSummary summarise(const std::vector<MoveSample>& samples) {
  MoveSummary m;
  distribution::ForceFigures<4> forces;
  for (const MoveSample& s : samples) {
    forces.add(s.applied, s.time);
    m.max_error_x_mm = std::max(m.max_error_x_mm, 1e3 * std::abs(s.error.x()));
    m.max_error_y_mm = std::max(m.max_error_y_mm, 1e3 * std::abs(s.error.y()));
    m.max_error_theta_deg = std::max(m.max_error_theta_deg, units::degrees(std::abs(s.error.z())));
    const Pose true_error = s.desired - s.actual;
    m.max_true_error_xy_mm =
        std::max(m.max_true_error_xy_mm, 1e3 * true_error.head<2>().cwiseAbs().maxCoeff());
    m.peak_speed = std::max(m.peak_speed, s.velocity.head<2>().norm());
    m.peak_rotation_speed = std::max(m.peak_rotation_speed, std::abs(s.velocity.z()));
    m.peak_accel_g = std::max(m.peak_accel_g, s.acceleration.head<2>().norm() / kGravity);
    m.peak_drive_speed = std::max(m.peak_drive_speed, s.drive_speed.cwiseAbs().maxCoeff());
    m.peak_null_projection = std::max(m.peak_null_projection, std::abs(s.lambda));
  }
  m.peak_force = forces.peak();
  m.peak_force_per_drive = forces.peakPerDrive();
  m.rms_force = forces.rms();
  m.rms_force_per_drive = forces.rmsPerDrive();
  if (!samples.empty()) {
    m.final_error_xy_mm = 1e3 * samples.back().error.head<2>().cwiseAbs().maxCoeff();
  }
  return m;
}

}  // namespace nacelle::experiment
