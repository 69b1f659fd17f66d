// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An identification run's excitation as a machine runs it: per coordinate c a finite Fourier
// series of velocity,
//   ẋ_c(t) = Σ_h a_ch cos(hωt) + b_ch sin(hωt),  h = 1..H,
//   x_c(t) = start_c + Σ_h (a_ch sin(hωt) + b_ch (1 − cos(hωt))) / (hω),
// periodic, at rest at the start at t = 0 and after each period when Σ_h a_ch = 0 (ẋ(0) = 0)
// and Σ_h h b_ch = 0 (ẍ(0) = 0). The coefficients live in fixed-capacity storage, so copying,
// checking and running an excitation allocates nothing: nacelle-rt runs it in its cycle. How
// the coefficients are chosen is the identification's (identification/*_excitation.hpp).

#include <Eigen/Core>

#include "control/five_bar_controller.hpp"
#include "trajectory/setpoint.hpp"

namespace nacelle::trajectory {

/// The most harmonics an excitation may have (the link carries this many per coordinate).
inline constexpr int kMaxHarmonics = 8;
/// Coefficients: a row per coordinate (at most 3), a column per harmonic h − 1.
using FourierCoefficients =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxHarmonics>;

/// Position, velocity and acceleration of the series (a, b: coordinates × harmonics) at t,
/// added to `position` (which holds the start) and written to `velocity`, `acceleration`.
void addFourierSeries(const Eigen::Ref<const Eigen::MatrixXd>& a,
                      const Eigen::Ref<const Eigen::MatrixXd>& b, double period, double t,
                      Eigen::Ref<Eigen::VectorXd> position, Eigen::Ref<Eigen::VectorXd> velocity,
                      Eigen::Ref<Eigen::VectorXd> acceleration);

/// What makes a series unfit to run, or nullptr: a coefficient or the period not finite, no
/// harmonic or more than kMaxHarmonics, a period outside [0.5, 60] s or periods outside
/// [1, 100], a start not at rest (|Σ_h a_ch| or |Σ_h h b_ch| above 1e-9 of the largest
/// coefficient: the setpoint would jump in speed or acceleration). No allocation.
const char* seriesProblem(const FourierCoefficients& a, const FourierCoefficients& b, double period,
                          int periods);

/// ARCHI's excitation of the nacelle's (x, y, θ).
struct CartesianExcitation {
  planar::Pose start = planar::Pose::Zero();  ///< at rest here at t = 0 and after each period
  double period = 0.0;                        ///< s
  int periods = 1;
  FourierCoefficients a, b;  ///< (m/s, rad/s): row c, column h − 1

  double duration() const { return period * periods; }
  int harmonics() const { return static_cast<int>(a.cols()); }
  /// Pose, velocity and acceleration at t (s); at rest at the start beyond [0, duration].
  CartesianSetpoint at(double t) const;
};

/// DexTAR's excitation of the platform's (x, y).
struct FiveBarExcitation {
  five_bar::Point start = five_bar::Point::Zero();  ///< at rest here at t = 0 and each period
  double period = 0.0;                              ///< s
  int periods = 1;
  FourierCoefficients a, b;  ///< (m/s): row x, y; column h − 1

  double duration() const { return period * periods; }
  int harmonics() const { return static_cast<int>(a.cols()); }
  /// The platform's setpoint at t (s); at rest at the start beyond [0, duration].
  control::FiveBarDesired at(double t) const;
};

}  // namespace nacelle::trajectory
