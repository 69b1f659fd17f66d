// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/archi_calibration_run.hpp"

#include <algorithm>
#include <cmath>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle::experiment {

CalibrationRecording recordArchiCalibration(const archi::ArchiModel& nominal,
                                            const control::ArchiControlSettings& control,
                                            const plant::ArchiPlantSettings& plant_settings,
                                            const std::vector<Pose>& poses,
                                            const CalibrationRunSettings& settings) {
  CalibrationRecording out;
  if (poses.empty()) return out;
  const double period = 1.0 / control.rate;
  plant::ArchiPlant plant(nominal, plant_settings, period);
  control::ArchiController controller(nominal, control);
  controller.selectStrategy(settings.strategy, 0.0);
  controller.setAppliedStrategiesOnly(true);
  if (!plant.reset(poses[0]) || !controller.reset(plant.feedback().position)) {
    out.plant_healthy = false;
    return out;
  }
  const archi::ArchiDynamics dynamics(nominal);
  distribution::TwoArmLike two_arm(control.preload);
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  const distribution::ForceDistribution* by_strategy[] = {&two_arm, &min2, &min_inf};
  const distribution::ForceDistribution& distribution =
      *by_strategy[static_cast<int>(settings.strategy)];

  // Runs the controller against the plant for `duration` s along `move` (held at its end),
  // averaging the readings over the last `record` s into `mean`, and into `drift` how far the
  // mean of that time's second half lies from its first half's.
  auto run = [&](const trajectory::CartesianMove& move, double duration, double record,
                 DriveVector& mean, double& drift) {
    const int cycles = static_cast<int>(std::ceil(duration / period));
    const int recorded = std::min(cycles, static_cast<int>(std::ceil(record / period)));
    mean.setZero();
    DriveVector first_half = DriveVector::Zero();
    drift = 0.0;
    for (int n = 0; n < cycles; ++n) {
      const plant::DriveFeedback feedback = plant.feedback();
      if (n >= cycles - recorded) {
        mean += feedback.position;
        if (n < cycles - recorded / 2) first_half += feedback.position;
        out.max_rest_speed = std::max(out.max_rest_speed, plant.trueVelocity().head<2>().norm());
      }
      const control::ControlOutput& control_out =
          controller.step(feedback.position, feedback.velocity, move.at(n * period));
      // An estimate that fails drives nothing: say so rather than record a robot adrift.
      if (!control_out.valid || !plant.step(control_out.applied)) return false;
      out.simulated_time += period;
    }
    if (recorded >= 2) {
      const int early = recorded - recorded / 2;
      const DriveVector second_half = (mean - first_half) / (recorded / 2);
      drift = (second_half - first_half / early).cwiseAbs().maxCoeff();
      mean /= recorded;
    }
    return true;
  };
  auto keep = [&](int index, const DriveVector& mean, double drift) {
    if (drift > settings.max_rest_drift) {
      out.not_at_rest.push_back(index);
      return;
    }
    out.readings.push_back(mean);
    out.true_poses.push_back(plant.truePose());
    out.pose_index.push_back(index);
  };

  // The first pose: hold where the controller sees the robot.
  Pose target = controller.estimate();
  DriveVector mean;
  double drift = 0.0;
  const trajectory::MotionProfile hold(trajectory::ProfileKind::kQuintic, settings.min_move_time);
  if (!run(trajectory::CartesianMove(target, target, hold),
           settings.settle_time + settings.record_time, settings.record_time, mean, drift)) {
    out.plant_healthy = false;
    return out;
  }
  keep(0, mean, drift);

  for (std::size_t k = 1; k < poses.size(); ++k) {
    const Pose& next = poses[k];
    const double duration = std::max(
        {settings.min_move_time, (next.head<2>() - target.head<2>()).norm() / settings.max_speed,
         std::abs(next.z() - target.z()) / settings.max_rotation_speed});
    // From the setpoint the controller holds, so the move starts where it is told to be.
    const trajectory::CartesianMove move(
        target, next, trajectory::MotionProfile(trajectory::ProfileKind::kQuintic, duration));
    if (!trajectory::checkMove(move, dynamics, distribution).ok()) {
      out.refused.push_back(static_cast<int>(k));
      continue;
    }
    if (!run(move, duration + settings.settle_time + settings.record_time, settings.record_time,
             mean, drift)) {
      out.plant_healthy = false;
      return out;
    }
    target = next;
    keep(static_cast<int>(k), mean, drift);
  }
  return out;
}

}  // namespace nacelle::experiment
