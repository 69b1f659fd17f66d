// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/dextar_crossing_experiment.hpp"
#include "units/angles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nacelle::experiment {
namespace {

/// Signed distance of C from the line B→D (m), positive on its left.
double lineDistance(const five_bar::Elbows& e, const five_bar::Point& c) {
  const five_bar::Point bd = e.d - e.b, bc = c - e.b;
  return (bd.x() * bc.y() - bd.y() * bc.x()) / bd.norm();
}
}  // namespace

CrossingRun runCrossing(const five_bar::FiveBarModel& model,
                        const control::FiveBarControlSettings& control,
                        const plant::FiveBarPlantParameters& plant_parameters,
                        const CrossingSettings& settings) {
  const double period = 1.0 / control.rate;
  const five_bar::FiveBarKinematics kinematics(model);
  const trajectory::CrossingTrajectory path(settings.start, settings.turn,
                                            kinematics.axisSingularPoint(), settings.crossing_time,
                                            settings.duration);
  plant::FiveBarPlant plant(model, plant_parameters, period);
  control::FiveBarController controller(model, control);
  controller.setOverconstraint(settings.eta);
  CrossingRun run;
  run.planned_crossings = {settings.crossing_time, settings.duration - settings.crossing_time};
  if (!path.monotonic() || !plant.reset(settings.start)) {
    run.summary.plant_healthy = false;
    return run;
  }
  const int start_mode = kinematics.delta(plant.state().x, plant.state().q) >= 0.0 ? 1 : -1;
  if (!controller.reset(plant.measuredAngles(), start_mode)) {
    run.summary.plant_healthy = false;
    return run;
  }

  const int cycles = static_cast<int>(std::ceil((path.duration() + settings.settle_time) / period));
  run.samples.reserve(static_cast<std::size_t>(cycles));
  bool healthy = true;
  for (int n = 0; n < cycles && healthy; ++n) {
    // The cycle at t reads the encoders, computes and commands; the plant then moves one
    // period under that command.
    const double t = n * period;
    const trajectory::PathPoint p = path.at(t);
    const control::FiveBarDesired desired{p.position, p.velocity, p.acceleration};
    const control::FiveBarControlOutput& out = controller.step(plant.measuredAngles(), desired);

    CrossingSample s;
    s.time = t;
    s.desired = p.position;
    s.actual = plant.state().x;
    s.estimate = out.estimate;
    s.q = plant.state().q;
    s.q_desired = out.q_desired;
    s.error = s.q - s.q_desired;
    s.torque = out.torque;
    s.applied = out.applied;
    s.tau_general = out.tau_general;
    s.tau_cancelling = out.tau_cancelling;
    // The true elbows, the plant's own, for δ, the line and the tensions: their trigonometry
    // is a good part of a cycle's record.
    const five_bar::Elbows& elbows = plant.stateElbows();
    s.delta = kinematics.delta(s.actual, elbows);
    s.delta_estimate = out.delta;
    s.sigma = out.sigma;
    s.line_distance = lineDistance(elbows, s.actual);
    // The controller's elbows of the same measured angles.
    s.line_distance_estimate = lineDistance(out.measured_elbows, s.estimate);
    s.chain_tension = plant.chainTensions(elbows);
    s.assembly_mode = s.delta >= 0.0 ? 1 : -1;
    s.assembly_mode_estimate = out.assembly_mode;
    s.saturated = out.saturated;
    s.coasting = out.coasting;
    run.samples.push_back(s);
    healthy = out.valid && plant.step(out.applied);
  }
  run.summary = summarise(run.samples, period, settings.mode_hysteresis);
  run.summary.plant_healthy = healthy;
  // The trajectory's own speed at the first crossing.
  run.summary.crossing_speed = path.at(settings.crossing_time).velocity.norm();
  return run;
}

CrossingSummary summarise(const std::vector<CrossingSample>& samples, double period,
                          double mode_hysteresis) {
  CrossingSummary m;
  if (samples.empty()) return m;
  m.min_abs_delta = std::abs(samples.front().delta);
  m.min_line_distance_mm = 1e3 * std::abs(samples.front().line_distance);
  m.min_line_distance_estimate_mm = 1e3 * std::abs(samples.front().line_distance_estimate);
  const int start_mode = samples.front().delta >= 0.0 ? 1 : -1;
  int mode = start_mode;
  double mismatch_ms = 0.0;
  for (const CrossingSample& s : samples) {
    m.max_joint_error_deg =
        std::max(m.max_joint_error_deg, units::degrees(s.error.cwiseAbs().maxCoeff()));
    m.max_position_error_mm =
        std::max(m.max_position_error_mm, 1e3 * (s.actual - s.desired).norm());
    m.max_abs_torque = std::max(m.max_abs_torque, s.torque.cwiseAbs().maxCoeff());
    m.min_abs_delta = std::min(m.min_abs_delta, std::abs(s.delta));
    m.min_line_distance_mm = std::min(m.min_line_distance_mm, 1e3 * std::abs(s.line_distance));
    m.min_line_distance_estimate_mm =
        std::min(m.min_line_distance_estimate_mm, 1e3 * std::abs(s.line_distance_estimate));
    m.max_estimate_error_mm =
        std::max(m.max_estimate_error_mm, 1e3 * (s.estimate - s.actual).norm());
    m.max_chain_compression = std::max(m.max_chain_compression, -s.chain_tension.minCoeff());
    if (s.saturated) m.saturated_ms += 1e3 * period;
    // A change counts once δ is clearly on the other side.
    if (mode * s.delta < -mode_hysteresis) {
      mode = -mode;
      ++m.assembly_mode_changes;
    }
    if (s.assembly_mode_estimate != s.assembly_mode && std::abs(s.delta) > mode_hysteresis) {
      ++m.mode_estimate_errors;
      mismatch_ms += 1e3 * period;
      m.longest_mode_mismatch_ms = std::max(m.longest_mode_mismatch_ms, mismatch_ms);
    } else if (s.assembly_mode_estimate == s.assembly_mode) {
      mismatch_ms = 0.0;
    }
  }
  m.final_joint_error_deg = units::degrees(samples.back().error.cwiseAbs().maxCoeff());
  m.crossed = m.assembly_mode_changes >= 2 && mode == start_mode;
  m.mode_tracking_matched = m.mode_estimate_errors == 0;
  return m;
}

}  // namespace nacelle::experiment
