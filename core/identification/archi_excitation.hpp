// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An excitation run for ARCHI's identification: per task coordinate c (x, y, θ) a finite
// Fourier series of velocity,
//   ẋ_c(t) = Σ_h a_ch cos(hωt) + b_ch sin(hωt),  h = 1..H,
//   x_c(t) = start_c + Σ_h (a_ch sin(hωt) + b_ch (1 − cos(hωt))) / (hω),
// periodic (several periods average the noise), starting and ending at rest at the start pose:
// Σ_h a_ch = 0 gives ẋ(0) = 0 and Σ_h h b_ch = 0 gives ẍ(0) = 0, so the last harmonic's
// coefficients follow from the others. The free ones are optimised (NLopt, COBYLA, from
// several seeded starts) for the condition number of the column-scaled regressor over one
// period, inside the workspace and strokes (with margins), the drives' speed and force limits
// (min-norm forces of the nominal model).

#include <string>

#include <Eigen/Core>

#include "identification/excitation_design.hpp"
#include "robots/archi/archi_model.hpp"
#include "trajectory/excitation.hpp"

namespace nacelle::identification {

/// As nacelle-rt runs it (trajectory/excitation.hpp).
using ArchiExcitation = trajectory::CartesianExcitation;

struct ArchiExcitationOptions {
  archi::Pose start{1.15, -0.55, 0.0};
  double period = 5.0;  ///< s
  int periods = 4;
  int harmonics = 4;
  int starts = 6;         ///< seeded starting points of the local optimiser
  int evaluations = 600;  ///< per start
  int samples = 200;      ///< per period, for the condition number
  /// Shares of the limits the run may use, the rest left to the feedback loop and the model's
  /// error.
  double speed_margin = 0.7, force_margin = 0.6;
  double stroke_margin = 0.02;   ///< m inside each stroke end
  double max_coefficient = 1.5;  ///< bound on each |a_ch|, |b_ch| (m/s, rad/s)
};

using ArchiExcitationDesign = ExcitationDesign<ArchiExcitation>;

/// The best excitation found from `seed` (the same seed gives the same excitation).
ArchiExcitationDesign designArchiExcitation(const archi::ArchiModel& model,
                                            const ArchiExcitationOptions& options, unsigned seed);

/// How far the excitation is past its limits at 2 ms samples over one period: ≤ 0 within
/// every limit (the largest share of a limit used, minus one), with the first problem named.
double excitationViolation(const archi::ArchiModel& model, const ArchiExcitation& excitation,
                           const ArchiExcitationOptions& options, int samples,
                           std::string* problem = nullptr);

/// The regressor's column-scaled condition number over `samples` instants of one period.
double excitationCondition(const archi::ArchiModel& model, const ArchiExcitation& excitation,
                           int samples);

}  // namespace nacelle::identification
