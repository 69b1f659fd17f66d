// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An excitation run for DexTAR's identification: a periodic Fourier series of the platform's
// (x, y) (fourier_series.hpp), at rest at its start at t = 0 and after each period, the free
// coefficients optimised (NLopt, COBYLA, from several seeded starts) for the condition number
// of the column-scaled regressor over one period, within reach and the move check's margins
// (five_bar_move_check.hpp: Type 1 measure ≥ 0.1, |δ| ≥ αε = 0.2, the start's assembly mode),
// a share of the torque limit by the general model's inverse dynamics and of the motor speed
// trip (rt/machine/machine_settings.hpp, DexTAR: 40 rad/s).

#include <string>

#include <Eigen/Core>

#include "control/five_bar_controller.hpp"
#include "identification/excitation_design.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"
#include "trajectory/excitation.hpp"

namespace nacelle::identification {

/// As nacelle-rt runs it (trajectory/excitation.hpp).
using FiveBarExcitation = trajectory::FiveBarExcitation;

struct FiveBarExcitationOptions {
  /// Between the Type 2 singularity (y ≈ 0.084 m on the axis) and the reach (≈ 0.17 m).
  five_bar::Point start{0.0, 0.13};
  double period = 1.0;  ///< s
  int periods = 10;
  int harmonics = 4;
  int starts = 4;                         ///< seeded starting points of the local optimiser
  int evaluations = 400;                  ///< per start
  int samples = 100;                      ///< per period, for the condition number and the limits
  double type1_margin = 0.1, zone = 0.2;  ///< as trajectory::FiveBarCheckLimits
  /// Shares of the torque limit (the rest for the feedback and the model's error) and of the
  /// motor speed trip.
  double torque_share = 0.6;
  double max_motor_speed = 20.0;  ///< rad/s, half the supervisor's trip
  double max_coefficient = 0.5;   ///< bound on each |a_ch|, |b_ch| (m/s)
};

using FiveBarExcitationDesign = ExcitationDesign<FiveBarExcitation>;

/// The best excitation found from `seed` (the same seed gives the same excitation). `model`'s
/// controller settings give the torque check's model and limit.
FiveBarExcitationDesign designFiveBarExcitation(const five_bar::FiveBarModel& model,
                                                const control::FiveBarControlSettings& control,
                                                const FiveBarExcitationOptions& options,
                                                unsigned seed);

/// How far the excitation is past its limits at `samples` instants over one period: ≤ 0 within
/// every limit (the largest share of a limit used, minus one), with the first problem named.
double excitationViolation(const control::FiveBarController& controller,
                           const FiveBarExcitation& excitation,
                           const FiveBarExcitationOptions& options, int samples,
                           std::string* problem = nullptr);

/// The regressor's column-scaled condition number over `samples` instants of one period.
double excitationCondition(const five_bar::FiveBarKinematics& kinematics,
                           const FiveBarExcitation& excitation, int samples);

}  // namespace nacelle::identification
