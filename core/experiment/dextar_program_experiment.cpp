// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/dextar_program_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "trajectory/cartesian_move.hpp"
#include "trajectory/crossing_trajectory.hpp"
#include "units/angles.hpp"

namespace nacelle::experiment {
namespace {

constexpr double kModeHysteresis = 0.01;  // as the crossing experiment's

void accumulate(DextarStepMeasured& into, const DextarStepMeasured& step) {
  if (step.peak_torque > into.peak_torque) {
    into.peak_torque = step.peak_torque;
    into.peak_motor = step.peak_motor;
  }
  into.max_joint_error_deg = std::max(into.max_joint_error_deg, step.max_joint_error_deg);
  into.max_position_error_mm = std::max(into.max_position_error_mm, step.max_position_error_mm);
  into.saturated_ms += step.saturated_ms;
  into.assembly_mode_changes += step.assembly_mode_changes;
}

}  // namespace

DextarProgramRun runDextarProgram(const five_bar::FiveBarModel& model,
                                  const control::FiveBarControlSettings& control_settings,
                                  const plant::FiveBarPlantParameters& plant_parameters,
                                  const program::Program& program,
                                  const program::DextarProgramPreview& preview, bool keep_samples) {
  DextarProgramRun run;
  run.total.ran = true;
  if (!preview.ok || preview.steps.empty()) {
    run.problem = preview.ok ? "the program has no steps" : "the program was refused";
    return run;
  }
  const double period = 1.0 / control_settings.rate;
  const five_bar::FiveBarKinematics kinematics(model);
  plant::FiveBarPlant plant(model, plant_parameters, period);
  control::FiveBarController controller(model, control_settings);
  if (!plant.reset(preview.steps.front().from) || !controller.reset(plant.measuredAngles(), 1)) {
    run.problem = "the start is out of reach";
    return run;
  }
  const trajectory::CrossingTrajectory crossing(program::kCrossingStart, five_bar::Point(0.0, 0.02),
                                                kinematics.axisSingularPoint(), 0.3,
                                                program::kCrossingDuration);
  int mode = kinematics.delta(plant.state().x, plant.state().q) >= 0.0 ? 1 : -1;
  // The preview lists a pass that starts where the first did only once (it is the same path):
  // the robot still runs it `repeat` times, and each step's figures cover every pass.
  bool collapsed = program.repeat > 1;
  for (const program::DextarStepPreview& sp : preview.steps) collapsed = collapsed && sp.pass == 1;
  const int passes = collapsed ? program.repeat : 1;
  run.steps.resize(preview.steps.size());
  double program_time = 0.0;
  for (int pass = 1; pass <= passes; ++pass)
    for (std::size_t k = 0; k < preview.steps.size(); ++k) {
      const program::DextarStepPreview& sp = preview.steps[k];
      DextarStepMeasured m;
      m.step = sp.step;
      m.pass = sp.pass;
      m.kind = sp.kind;
      const program::Step& step = program.steps.at(static_cast<std::size_t>(sp.step - 1));
      const trajectory::CartesianMove move(
          planar::Pose(sp.from.x(), sp.from.y(), 0.0), planar::Pose(sp.to.x(), sp.to.y(), 0.0),
          trajectory::MotionProfile(step.profile, std::max(sp.duration, 1e-3)));
      const int cycles = static_cast<int>(std::lround(sp.duration / period));
      for (int n = 0; n < cycles; ++n) {
        const double t = n * period;
        control::FiveBarDesired desired;
        switch (sp.kind) {
          case program::StepKind::kCrossing: {
            const trajectory::PathPoint p = crossing.at(t);
            desired = {p.position, p.velocity, p.acceleration};
            break;
          }
          case program::StepKind::kMove: {
            const trajectory::CartesianSetpoint s = move.at(t);
            desired = {s.pose.head<2>(), s.velocity.head<2>(), s.acceleration.head<2>()};
            break;
          }
          default:
            desired.position = sp.from;
            break;
        }
        const control::FiveBarControlOutput& out = controller.step(plant.measuredAngles(), desired);
        if (!out.valid || !plant.step(out.applied)) {
          run.problem = "step " + std::to_string(sp.step) + " of pass " + std::to_string(pass) +
                        ": the controller or the plant failed";
          accumulate(run.steps[k], m);
          accumulate(run.total, m);
          return run;
        }
        for (int i = 0; i < 2; ++i)
          if (std::abs(out.torque[i]) > m.peak_torque) {
            m.peak_torque = std::abs(out.torque[i]);
            m.peak_motor = i;
          }
        m.max_joint_error_deg =
            std::max(m.max_joint_error_deg, units::degrees(out.error.cwiseAbs().maxCoeff()));
        m.max_position_error_mm =
            std::max(m.max_position_error_mm, 1e3 * (plant.state().x - desired.position).norm());
        if (out.saturated) m.saturated_ms += 1e3 * period;
        if (keep_samples) {
          DextarProgramSample sample;
          sample.time = program_time + t;
          sample.step = sp.step;
          sample.pass = collapsed ? pass : sp.pass;
          sample.desired = desired.position;
          sample.estimate = out.estimate;
          sample.torque = out.torque;
          sample.applied = out.applied;
          sample.error = out.error;
          run.samples.push_back(sample);
        }
        const double delta = kinematics.delta(plant.state().x, plant.state().q);
        if (keep_samples) {
          // After the plant's step: where this cycle's command took the platform.
          run.samples.back().actual = plant.state().x;
          run.samples.back().delta = delta;
        }
        if (mode * delta < -kModeHysteresis) {
          mode = -mode;
          ++m.assembly_mode_changes;
        }
      }
      program_time += cycles * period;
      DextarStepMeasured& into = run.steps[k];
      into.step = m.step;
      into.pass = m.pass;
      into.kind = m.kind;
      into.ran = true;
      accumulate(into, m);
      accumulate(run.total, m);
    }
  run.completed = true;
  return run;
}

}  // namespace nacelle::experiment
