// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's dynamic parameters from a recorded run (offline; allocates): the encoders' angles
// and the commanded torques at the control rate, in; the base parameters, their %σ and what
// the run could not see, out.
//
// The pipeline, as ARCHI's (archi_identification.hpp): the angles low-passed forward and
// backward (zero phase), q̇ and q̈ by central differences, the platform by forward kinematics
// in the run's assembly mode (a run that stays out of the singular zone never changes it);
// the regressor (five_bar_regressor.hpp) and the torques through the same low-pass (parallel
// filtering) and decimated; samples in the singular zone |δ| < min_delta, and those whose
// filtered values they reach, left out; base parameters and weighted least squares
// (base_least_squares.hpp, one row group per motor). What is identifiable:
// five_bar_parameters.hpp.

#include <string>
#include <vector>

#include "identification/base_least_squares.hpp"
#include "identification/five_bar_parameters.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::identification {

/// A run as the controller saw it, one entry per control period.
struct FiveBarRecording {
  double period = 0.0;                     ///< s
  int assembly_mode = 1;                   ///< the sign of δ the run stays in
  std::vector<double> time;                ///< s
  std::vector<five_bar::Joints> position;  ///< rad, the encoders' readings
  std::vector<five_bar::Joints> torque;    ///< N·m, the commanded torques
};

struct FiveBarIdentificationOptions {
  double cutoff = 25.0;             ///< Hz, the angles' zero-phase low-pass
  double decimation_cutoff = 10.0;  ///< Hz, both sides of the model before decimation
  int decimation = 10;              ///< keep every n-th filtered sample (1 kHz → 100 Hz)
  double edge = 0.2;                ///< s left out at each end (the filters' start-up)
  /// The singular zone (the move check's αε, five_bar_move_check.hpp): the model degenerates
  /// inside it.
  double min_delta = 0.2;
  /// rad/s over which the regressor's Coulomb sign changes; of the order of the filtered
  /// velocity's noise, and parallel filtering smooths both sides alike.
  double coulomb_width = 0.01;
  /// rad/s: a motor's equation is left out of a sample where it moves slower. At a reversal
  /// the motor sticks for a moment and the friction is not the model's sign of the filtered
  /// velocity; a reversal is also where the acceleration peaks, so that error would land on
  /// the inertia (+5 to +17 % in the tests' runs without it).
  double min_speed = 0.5;
  double rank_tolerance = 1e-3;  ///< see BaseLeastSquaresProblem
};

enum class FiveBarIdentificationOutcome {
  kIdentified,    ///< every parameter base
  kPartial,       ///< some parameters not base (they keep the nominal value)
  kBadRecording,  ///< refused: see `problem`
};

struct FiveBarRegression {
  Eigen::MatrixXd regressor;  ///< a row per kept sample and moving motor
  Eigen::VectorXd measured;   ///< the filtered torques (N·m)
  Eigen::VectorXi row_group;  ///< the motor of each row, 0 or 1
  int excluded = 0;           ///< samples left out for the singular zone
  std::string problem;        ///< why the recording was refused; empty otherwise
};

struct FiveBarIdentification {
  FiveBarIdentificationOutcome outcome = FiveBarIdentificationOutcome::kBadRecording;
  std::string problem;
  FiveBarParameterVector nominal = FiveBarParameterVector::Zero(), identified = nominal;
  BaseLeastSquaresSolution solution;  ///< per parameter in FiveBarParameterVector's order
  int samples = 0;                    ///< equations used in the fit
  int excluded = 0;                   ///< left out for the singular zone
  /// Frictions the unconstrained fit put below zero, held at 0 (their σ is NaN): the run sees
  /// none of them.
  std::vector<bool> held_at_zero;
};

/// The stacked regressor and torques of a recording; refused (problem set) with fewer than 2 s,
/// unequal lengths, a gap, a value that is not finite, or angles no platform fits.
FiveBarRegression fiveBarRegression(const five_bar::FiveBarModel& model,
                                    const FiveBarRecording& recording,
                                    const FiveBarIdentificationOptions& options = {});

/// `nominal` gives the values non-base parameters keep and each parameter's scale.
FiveBarIdentification identifyFiveBar(const five_bar::FiveBarModel& model,
                                      const FiveBarParameterVector& nominal,
                                      const FiveBarRecording& recording,
                                      const FiveBarIdentificationOptions& options = {});

/// RMS of (predicted − measured) over RMS of measured (%), with parameters θ.
double predictionErrorPercent(const FiveBarRegression& regression,
                              const FiveBarParameterVector& theta);

}  // namespace nacelle::identification
