// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Self-calibration of ARCHI's drive offsets (and optionally its arm length and nacelle half
// width) from the fourth encoder: no external measurement.
//
// A reading m (m, 4) taken at rest at an unknown pose x is m = IK(x; L, d) + o + noise, o the
// drive offsets (what each sensor reads beyond the truth). Three drives fix the pose; the
// fourth is one loop-closure equation per reading. The poses are eliminated (variable
// projection): for given parameters each reading's pose is the forward kinematics'
// least-squares pose of m − o, and what is left is its residual along n, the unit left null
// vector of J_m (nᵀ J_m = 0):  e = nᵀ (m − o − IK(x; L, d)),  ∂e/∂p = −nᵀ [I₄ | ∂q/∂L | ∂q/∂d].
// Levenberg–Marquardt on the stacked e; the reduced Jacobian's normal matrix is the Schur
// complement of the joint (poses + parameters) problem, so its inverse gives the parameters'
// covariance.
//
// What cannot be observed (derived in the .cpp, shown by the singular values reported):
// - the common offset (o1 + o2 + o3 + o4)/4: J_m's x column is (1, 1, 1, 1), so nᵀ1 = 0 at every
//   pose. It is a translation of the whole nacelle along the rail. The gauge fixes it: offsets
//   are reported with zero mean, or relative to a reference drive (its offset 0), as asked.
// - x, the nacelle's position along the rail, tells nothing: every row depends on (y, θ) only.
//   Readings that differ only in x (or not at all) see only one combination.
// - the pair's relative shift (o3 + o4 − o1 − o2)/2 and the half width d enter the closure as
//   2d cos θ − shift: apart only if cos θ varies over the set (θ spread, not a small swing).
// - each pair's spread (o2 − o1)/2, (o4 − o3)/2 is seen through the arm's height, and only as far
//   as sin θ ≠ 0 (at θ = 0 and π both joint points sit at one height, and the closure sees d
//   only); the arm length L trades against both spreads unless the arm angles vary (y spread).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robots/archi/archi_model.hpp"
#include "robots/archi/archi_types.hpp"

namespace nacelle::calibration {

using archi::DriveVector;
using archi::Pose;

/// Which drive's offset the reported offsets are relative to.
enum class OffsetGauge {
  kZeroMean,         ///< o1 + o2 + o3 + o4 = 0 (the minimum-norm choice)
  kRelativeToDrive,  ///< o_reference = 0 (that drive is homed by other means)
};

struct ArchiCalibrationOptions {
  bool estimate_arm_length = false;  ///< L, common to the four arms
  bool estimate_half_width = false;  ///< d
  OffsetGauge gauge = OffsetGauge::kZeroMean;
  int reference_drive = 0;  ///< 0–3, for kRelativeToDrive
  /// Offsets to start from (m, 4), e.g. the ones a previous calibration found.
  DriveVector initial_offsets = DriveVector::Zero();
  int max_iterations = 50;
  /// Converged when the largest parameter step is below this (m): far below any encoder.
  double step_tolerance = 1e-10;
  /// A direction whose singular value is below this fraction of the largest counts as
  /// unobservable: its σ would be more than 1000 times the best-seen direction's (for 30
  /// readings and 3 µm of noise, about 0.25 mm). Every column is m of residual per m of
  /// parameter, so no column scaling is needed.
  double min_singular_ratio = 1e-3;

  /// As both programs' calibrate commands take it: `geometry` estimates L and d too;
  /// `reference_drive` 1–4 holds that drive's offset at zero, 0 the offsets' mean.
  static ArchiCalibrationOptions asAsked(bool geometry, int reference_drive) {
    ArchiCalibrationOptions o;
    o.estimate_arm_length = geometry;
    o.estimate_half_width = geometry;
    if (reference_drive > 0) {
      o.gauge = OffsetGauge::kRelativeToDrive;
      o.reference_drive = reference_drive - 1;
    }
    return o;
  }
};

enum class CalibrationStatus {
  kSolved,
  kTooFewReadings,  ///< fewer readings than observable parameters + 1
  kNotFinite,       ///< a reading holds NaN or infinity (`reading` says which)
  kUnreachable,     ///< no pose explains a reading (`reading` says which)
  kUnobservable,    ///< the readings cannot tell some parameters apart (`unobservable`)
  kNotConverged,    ///< iteration limit; the estimates are the last iterate
  kInvalidOptions,  ///< e.g. a reference drive outside 1–4
};

/// A parameter combination the readings do not see: weights over the parameter names.
struct UnobservableDirection {
  std::vector<double> weights;  ///< over ArchiCalibrationResult::parameter_names, unit norm
  double singular_value = 0.0;  ///< m/m, as in singular_values
  bool gauge = false;           ///< the common offset, fixed by the gauge (always present)
};

struct ArchiCalibrationResult {
  CalibrationStatus status = CalibrationStatus::kTooFewReadings;
  int reading = -1;    ///< the reading a kNotFinite or kUnreachable refers to
  std::string reason;  ///< one sentence for the operator (empty when solved)

  /// Estimates, in the gauge of `gauge` (m, 4): subtract them from a reading to get the drive's
  /// true position (up to the common offset the gauge fixed).
  DriveVector offsets = DriveVector::Zero();
  DriveVector offset_sigma = DriveVector::Zero();  ///< m, one standard deviation, same gauge
  OffsetGauge gauge = OffsetGauge::kZeroMean;
  int reference_drive = -1;                         ///< the drive held at 0, -1 for zero mean
  double arm_length = 0.0, arm_length_sigma = 0.0;  ///< m (the model's, σ 0, if not estimated)
  double half_width = 0.0, half_width_sigma = 0.0;  ///< m (likewise)

  /// RMS over the readings of the loop-closure residual (m): with the initial parameters and
  /// with the estimates. The second is the encoders' noise seen through the closure.
  double rms_before = 0.0, rms_after = 0.0;
  int iterations = 0;

  /// Observability at the estimate (or, refused, at the start): singular values of the reduced
  /// Jacobian (N × parameters, m/m), largest first, with their right singular vectors (columns,
  /// over parameter_names). The last is always the common offset (0 up to rounding).
  std::vector<std::string> parameter_names;  ///< "o1" … "o4" [, "L"] [, "d"]
  Eigen::VectorXd singular_values;
  Eigen::MatrixXd singular_vectors;
  int observable_rank = 0;  ///< singular values above the threshold
  std::vector<UnobservableDirection> unobservable;
  /// The reduced Jacobian's condition number over the observable directions.
  double condition_number = 0.0;

  bool ok() const { return status == CalibrationStatus::kSolved; }
};

/// Estimate the offsets (and L, d if asked) from drive readings (m, 4 each) taken at rest at
/// unknown, different poses. `model` supplies the nominal geometry and the working side.
ArchiCalibrationResult calibrateArchi(const archi::ArchiModel& model,
                                      const std::vector<DriveVector>& readings,
                                      const ArchiCalibrationOptions& options = {});

/// One line per finding: status, estimates ± σ, residual RMS, singular values, unobservable
/// combinations written out ("0.50 o1 + 0.50 o2 + 0.50 o3 + 0.50 o4 (gauge)").
std::string describe(const ArchiCalibrationResult& result);
/// "0.707 o1 − 0.707 o2" for a direction over the names.
std::string describeDirection(const std::vector<double>& weights,
                              const std::vector<std::string>& names);

/// The zero-mean gauge: offsets o = B z with B (4×3) orthonormal and orthogonal to (1, 1, 1, 1),
/// so z holds exactly what the readings can see of the offsets (Helmert contrasts).
Eigen::Matrix<double, 4, 3> zeroMeanOffsetBasis();

/// The row of the reduced Jacobian at a pose, for consistent readings (the residual is 0 and
/// the row depends on the pose alone): −nᵀ [I₄ | ∂q/∂L | ∂q/∂d], columns as parameter_names with
/// both geometry columns present (6). The pose design maximises what these rows see.
Eigen::Matrix<double, 1, 6> loopClosureRow(const archi::ArchiModel& model, const Pose& pose);

}  // namespace nacelle::calibration
