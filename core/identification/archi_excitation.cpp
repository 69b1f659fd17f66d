// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/archi_excitation.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "identification/archi_regressor.hpp"
#include "identification/base_least_squares.hpp"
#include "identification/excitation_search.hpp"
#include "identification/fourier_series.hpp"
#include "robots/archi/archi_dynamics.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "robots/archi/normal_matrix.hpp"
#include "robots/friction.hpp"

namespace nacelle::identification {

namespace {

ArchiExcitation fromFree(const std::vector<double>& free, const ArchiExcitationOptions& o) {
  return restingExcitation<ArchiExcitation>(free, o);
}

struct Problem {
  const archi::ArchiModel* model;
  const ArchiExcitationOptions* options;
};

double objective(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  const auto* p = static_cast<const Problem*>(data);
  const double c = excitationCondition(*p->model, fromFree(x, *p->options), p->options->samples);
  // The logarithm keeps the optimiser's steps sensible from 1e6 down to 50.
  return std::isfinite(c) ? std::log(c) : 50.0;
}

double constraint(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  const auto* p = static_cast<const Problem*>(data);
  return excitationViolation(*p->model, fromFree(x, *p->options), *p->options, p->options->samples);
}

}  // namespace

double excitationCondition(const archi::ArchiModel& model, const ArchiExcitation& excitation,
                           int samples) {
  const ArchiRegressor regressor(model);
  Eigen::MatrixXd y(3 * samples, kArchiParameterCount);
  ArchiRegressorRows rows;
  for (int n = 0; n < samples; ++n) {
    const trajectory::CartesianSetpoint s = excitation.at(excitation.period * (n + 0.5) / samples);
    if (!regressor.rows(s.pose, s.velocity, s.acceleration, rows))
      return std::numeric_limits<double>::infinity();
    y.middleRows<3>(3 * n) = rows;
  }
  return scaledConditionNumber(y);
}

double excitationViolation(const archi::ArchiModel& model, const ArchiExcitation& excitation,
                           const ArchiExcitationOptions& o, int samples, std::string* problem) {
  const archi::ArchiDynamics dynamics(model);
  const archi::ArchiWorkspace workspace(model);
  LimitTally tally(problem);
  const auto note = [&](double usage, const auto& what) { tally.note(usage, what); };
  for (int n = 0; n <= samples; ++n) {
    const double t = excitation.period * n / samples;
    const trajectory::CartesianSetpoint s = excitation.at(t);
    const auto when = [t] { return "at t = " + std::to_string(t) + " s: "; };
    const archi::PoseVerdict verdict = workspace.check(s.pose, o.stroke_margin);
    if (!verdict.ok()) {
      // How far outside, for the optimiser: a pose fault costs at least its full limit.
      note(2.0 + workspace.softLimitExcess(s.pose, o.stroke_margin),
           [&] { return when() + describe(verdict); });
      if (!std::isfinite(tally.worst())) return 1e3;
      continue;
    }
    archi::MotionTerms terms;
    if (!dynamics.motionTerms(s.pose, s.velocity, terms)) return 1e3;
    // The forces the controller's model asks for, spread by the minimum norm, with friction.
    const archi::Wrench wrench =
        dynamics.inverseDynamics(terms.jm, s.pose, s.velocity, s.acceleration);
    const archi::NormalMatrix normal(terms.jm);
    archi::DriveVector force = terms.jm * normal.solve(wrench);
    for (int i = 0; i < 4; ++i) {
      const double v = terms.drive_velocity[i];
      force[i] += model.viscous_friction * v + model.coulomb_friction * friction::smoothSign(v);
      const archi::DriveLimits& limits = model.drives[static_cast<std::size_t>(i)];
      note(std::abs(v) / (o.speed_margin * limits.max_speed), [&] {
        return when() + "drive " + std::to_string(i + 1) + " at " + std::to_string(v) + " m/s";
      });
      note(std::abs(force[i]) / (o.force_margin * limits.max_force), [&] {
        return when() + "drive " + std::to_string(i + 1) + " needs " + std::to_string(force[i]) +
               " N";
      });
    }
  }
  return tally.worst();
}

ArchiExcitationDesign designArchiExcitation(const archi::ArchiModel& model,
                                            const ArchiExcitationOptions& options, unsigned seed) {
  Problem problem{&model, &options};
  // Starting points small enough to be inside the limits: the optimiser grows them.
  return bestOfStarts<ArchiExcitationDesign>(
      3 * 2 * (options.harmonics - 1), options.starts, 0.08, seed,
      {options.max_coefficient, options.evaluations, objective, constraint, &problem},
      [&](const std::vector<double>& x) {
        const ArchiExcitation e = fromFree(x, options);
        std::string why;
        const bool feasible = excitationViolation(model, e, options, 2500, &why) <= 0.0;
        return ArchiExcitationDesign{e, excitationCondition(model, e, options.samples), feasible,
                                     feasible ? std::string() : why};
      });
}

}  // namespace nacelle::identification
