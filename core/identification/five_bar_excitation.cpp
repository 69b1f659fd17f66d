// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/five_bar_excitation.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "identification/base_least_squares.hpp"
#include "identification/excitation_search.hpp"
#include "identification/five_bar_regressor.hpp"
#include "identification/fourier_series.hpp"

namespace nacelle::identification {

namespace {

FiveBarExcitation fromFree(const std::vector<double>& free, const FiveBarExcitationOptions& o) {
  return restingExcitation<FiveBarExcitation>(free, o);
}

struct Problem {
  const control::FiveBarController* controller;
  const FiveBarExcitationOptions* options;
};

double objective(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  const auto* p = static_cast<const Problem*>(data);
  const double c = excitationCondition(p->controller->kinematics(), fromFree(x, *p->options),
                                       p->options->samples);
  // The logarithm keeps the optimiser's steps sensible from 1e6 down to 10.
  return std::isfinite(c) ? std::log(c) : 50.0;
}

double constraint(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  const auto* p = static_cast<const Problem*>(data);
  return excitationViolation(*p->controller, fromFree(x, *p->options), *p->options,
                             p->options->samples);
}

}  // namespace

double excitationCondition(const five_bar::FiveBarKinematics& kinematics,
                           const FiveBarExcitation& excitation, int samples) {
  Eigen::MatrixXd y(2 * samples, kFiveBarParameterCount);
  FiveBarRegressorRows rows;
  for (int n = 0; n < samples; ++n) {
    const control::FiveBarDesired d = excitation.at(excitation.period * (n + 0.5) / samples);
    five_bar::Joints q, q_dot, q_ddot;
    // The regressor's own smoothing (FiveBarIdentificationOptions); no zone here, the
    // limits keep the excitation out of it.
    if (!fiveBarJointMotion(kinematics, d.position, d.velocity, d.acceleration, q, q_dot, q_ddot) ||
        !fiveBarRegressorRows(kinematics, d.position, q, q_dot, q_ddot, 0.01, 0.0, rows))
      return std::numeric_limits<double>::infinity();
    y.middleRows<2>(2 * n) = rows;
  }
  return scaledConditionNumber(y);
}

double excitationViolation(const control::FiveBarController& controller,
                           const FiveBarExcitation& excitation, const FiveBarExcitationOptions& o,
                           int samples, std::string* problem) {
  const five_bar::FiveBarKinematics& kinematics = controller.kinematics();
  five_bar::Joints q0;
  if (!kinematics.inverse(excitation.start, q0)) {
    if (problem) *problem = "the start is out of reach";
    return 1e3;
  }
  const int mode = kinematics.delta(excitation.start, q0) >= 0.0 ? 1 : -1;
  const double limit = controller.settings().torque_limit;
  LimitTally tally(problem);
  const auto note = [&](double usage, const auto& what) { tally.note(usage, what); };
  for (int n = 0; n <= samples; ++n) {
    const double t = excitation.period * n / samples;
    const control::FiveBarDesired d = excitation.at(t);
    const auto when = [t] { return "at t = " + std::to_string(t) + " s: "; };
    five_bar::Joints q, q_dot, q_ddot;
    if (!fiveBarJointMotion(kinematics, d.position, d.velocity, d.acceleration, q, q_dot, q_ddot)) {
      // Beyond the reach: how far, so the optimiser finds its way back.
      const double reach = 2.0 * kinematics.model().link_length;
      const double beyond = std::max((d.position - kinematics.motorA()).norm(),
                                     (d.position - kinematics.motorE()).norm()) /
                            reach;
      note(2.0 + beyond, [&] { return when() + "out of reach"; });
      continue;
    }
    // The measures' shares: 1 at the margin, above 1 inside it.
    const double delta = kinematics.delta(d.position, q);
    note(std::max(0.0, 2.0 - std::abs(delta) / o.zone) + (delta * mode < 0.0 ? 1.0 : 0.0),
         [&] { return when() + "|delta| = " + std::to_string(std::abs(delta)) + " in the zone"; });
    const double type1 = kinematics.type1Measure(d.position, q);
    note(2.0 - type1 / o.type1_margin,
         [&] { return when() + "type 1 measure " + std::to_string(type1); });
    five_bar::Joints torque;
    if (!controller.inverseDynamics(d, torque)) {
      note(2.0, [&] { return when() + "no inverse dynamics"; });
      continue;
    }
    for (int i = 0; i < 2; ++i) {
      note(std::abs(q_dot[i]) / o.max_motor_speed, [&] {
        return when() + "motor " + std::to_string(i + 1) + " at " + std::to_string(q_dot[i]) +
               " rad/s";
      });
      note(std::abs(torque[i]) / (o.torque_share * limit), [&] {
        return when() + "motor " + std::to_string(i + 1) + " needs " + std::to_string(torque[i]) +
               " N*m";
      });
    }
  }
  return tally.worst();
}

FiveBarExcitationDesign designFiveBarExcitation(const five_bar::FiveBarModel& model,
                                                const control::FiveBarControlSettings& control,
                                                const FiveBarExcitationOptions& options,
                                                unsigned seed) {
  const control::FiveBarController controller(model, control);
  Problem problem{&controller, &options};
  // Finer than the optimiser's samples: every control period.
  const int check_samples = static_cast<int>(std::ceil(options.period * control.rate));
  // Starting points small enough to be inside the limits: the optimiser grows them. COBYLA's
  // default first step is half the bounds' span: centimetres of motion at once.
  return bestOfStarts<FiveBarExcitationDesign>(
      2 * 2 * (options.harmonics - 1), options.starts, 0.02, seed,
      {options.max_coefficient, options.evaluations, objective, constraint, &problem,
       0.1 * options.max_coefficient},
      [&](const std::vector<double>& x) {
        const FiveBarExcitation e = fromFree(x, options);
        std::string why;
        const bool feasible =
            excitationViolation(controller, e, options, check_samples, &why) <= 0.0;
        return FiveBarExcitationDesign{
            e, excitationCondition(controller.kinematics(), e, options.samples), feasible,
            feasible ? std::string() : why};
      });
}

}  // namespace nacelle::identification
