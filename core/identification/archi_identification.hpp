// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's dynamic parameters from a recorded run (offline; allocates): the encoders' positions
// and the commanded drive forces at the control rate, in, the base parameters, their %σ and
// what the run could not see, out.
//
// The pipeline: the nacelle's pose from the four encoders (least squares, as the controller
// estimates it), so that the drives' motions in the regressor are those of one rigid nacelle;
// the pose low-passed forward and backward (zero phase); velocities and accelerations by
// central differences; the J_mᵀ-projected regressor (archi_regressor.hpp) and J_mᵀF at every
// sample, both through the same zero-phase low-pass (parallel filtering); every
// `decimation`-th sample kept (the filter leaves nothing above the new Nyquist, and fewer, less
// correlated rows keep %σ honest and the solve fast); base parameters and weighted least
// squares (base_least_squares.hpp). What is and is not identifiable: archi_parameters.hpp.

#include <string>
#include <vector>

#include "identification/archi_parameters.hpp"
#include "identification/base_least_squares.hpp"
#include "robots/archi/archi_model.hpp"

namespace nacelle::identification {

/// A run as the controller saw it, one entry per control period.
struct ArchiRecording {
  double period = 0.0;                       ///< s
  std::vector<double> time;                  ///< s
  std::vector<archi::DriveVector> position;  ///< m, the encoders' readings
  std::vector<archi::DriveVector> force;     ///< N, the commanded drive forces
};

struct ArchiIdentificationOptions {
  /// Hz, the pose's zero-phase low-pass before differentiation (several times the
  /// excitation's band).
  double cutoff = 30.0;
  /// Hz, the low-pass both sides of the model pass before decimation (parallel filtering).
  double decimation_cutoff = 10.0;
  int decimation = 10;           ///< keep every n-th filtered sample (2 kHz → 200 Hz)
  double edge = 0.1;             ///< s left out at each end (the filter's start-up)
  double rank_tolerance = 1e-3;  ///< see BaseLeastSquaresProblem
};

enum class ArchiIdentificationOutcome {
  kIdentified,    ///< every parameter base
  kPartial,       ///< some parameters not base (they keep the nominal value)
  kBadRecording,  ///< refused: see `problem`
};

struct ArchiIdentification {
  ArchiIdentificationOutcome outcome = ArchiIdentificationOutcome::kBadRecording;
  std::string problem;  ///< why a recording was refused
  ArchiDynamicParameters nominal, identified;
  BaseLeastSquaresSolution solution;  ///< per parameter in ArchiParameterVector's order
  int samples = 0;                    ///< used in the fit (after decimation and edges)
};

/// Refuses (kBadRecording) a recording with fewer than 2 s, unequal lengths, a time step other
/// than the period (a gap), or a value that is not finite (a fault). `nominal` gives the
/// geometry and the values non-base parameters keep.
ArchiIdentification identifyArchi(const archi::ArchiModel& nominal, const ArchiRecording& recording,
                                  const ArchiIdentificationOptions& options = {});

/// The stacked regressor and J_mᵀF of a recording, as identifyArchi fits them (3 rows a kept
/// sample, x, y, θ); empty with `problem` set when the recording is refused.
struct ArchiRegression {
  Eigen::MatrixXd regressor;
  Eigen::VectorXd measured;
  Eigen::VectorXi row_group;
  std::string problem;
};
ArchiRegression archiRegression(const archi::ArchiModel& nominal, const ArchiRecording& recording,
                                const ArchiIdentificationOptions& options = {});

/// RMS of (predicted − measured) over RMS of measured (%), of J_mᵀF on a recording, with
/// parameters θ: a validation run's figure of merit.
double predictionErrorPercent(const ArchiRegression& regression, const ArchiParameterVector& theta);

}  // namespace nacelle::identification
