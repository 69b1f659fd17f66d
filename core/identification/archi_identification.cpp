// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/archi_identification.hpp"

#include <cmath>
#include <optional>

#include "identification/archi_regressor.hpp"
#include "identification/recording_check.hpp"
#include "identification/zero_phase_derivatives.hpp"
#include "robots/archi/archi_forward_kinematics.hpp"

namespace nacelle::identification {
ArchiRegression archiRegression(const archi::ArchiModel& nominal, const ArchiRecording& recording,
                                const ArchiIdentificationOptions& options) {
  ArchiRegression out;
  out.problem = checkRecording(recording.period, recording.time, recording.position,
                               recording.force, options.edge, "forces");
  if (!out.problem.empty()) return out;
  const auto n = static_cast<Eigen::Index>(recording.time.size());
  const archi::ArchiForwardKinematics forward(nominal);
  Eigen::MatrixXd pose(n, 3), force(n, 4);
  std::optional<archi::Pose> guess;
  for (Eigen::Index k = 0; k < n; ++k) {
    const archi::ForwardSolution s =
        forward.leastSquares(recording.position[static_cast<std::size_t>(k)], guess);
    if (s.status == archi::ForwardStatus::kNoSolution) {
      out.problem = "no pose fits the encoders at sample " + std::to_string(k);
      return out;
    }
    guess = s.pose;
    pose.row(k) = s.pose.transpose();
    force.row(k) = recording.force[static_cast<std::size_t>(k)].transpose();
  }
  const double rate = 1.0 / recording.period;
  const Eigen::MatrixXd smooth_pose = zeroPhaseLowPass(pose, options.cutoff, rate);
  Eigen::MatrixXd velocity, acceleration;
  centralDifferences(smooth_pose, recording.period, velocity, acceleration);

  // The regressor and J_mᵀF at every sample, one row a sample: column 3p + g holds parameter
  // p's column of equation g (x, y, θ), the last three J_mᵀF.
  constexpr int kChannels = 3 * kArchiParameterCount + 3;
  Eigen::MatrixXd channels(n, kChannels);
  const ArchiRegressor regressor(nominal);
  ArchiRegressorRows y;
  Eigen::Vector3d wrench;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!regressor.rows(smooth_pose.row(k).transpose(), velocity.row(k).transpose(),
                        acceleration.row(k).transpose(), force.row(k).transpose(), y, wrench)) {
      out.problem = "the filtered pose is unreachable at sample " + std::to_string(k);
      return out;
    }
    channels.row(k).head<3 * kArchiParameterCount>() = y.reshaped().transpose();
    channels.row(k).tail<3>() = wrench.transpose();
  }
  // Parallel filtering (Gautier): both sides of the model through the same low-pass before
  // decimation. The forces then lose what the motion's filter took from the accelerations
  // (the feedback's answer to encoder counts), and a Coulomb force's sign change, sharp
  // within ±1 mm/s, is smoothed alike on both sides (a low-passed force against an unfiltered
  // sign biased Coulomb and viscous friction by 5–10 % in identification_test's runs).
  const Eigen::MatrixXd smooth = zeroPhaseLowPass(channels, options.decimation_cutoff, rate);

  const auto edge = static_cast<Eigen::Index>(std::ceil(options.edge * rate));
  const int step = std::max(1, options.decimation);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index k = edge; k < n - edge; k += step) kept.push_back(k);
  const auto rows = static_cast<Eigen::Index>(3 * kept.size());
  out.regressor.resize(rows, kArchiParameterCount);
  out.measured.resize(rows);
  out.row_group.resize(rows);
  for (std::size_t s = 0; s < kept.size(); ++s) {
    const auto r = static_cast<Eigen::Index>(3 * s);
    out.regressor.middleRows<3>(r) =
        smooth.row(kept[s]).head<3 * kArchiParameterCount>().reshaped(3, kArchiParameterCount);
    out.measured.segment<3>(r) = smooth.row(kept[s]).tail<3>().transpose();
    out.row_group.segment<3>(r) << 0, 1, 2;
  }
  return out;
}

ArchiIdentification identifyArchi(const archi::ArchiModel& nominal, const ArchiRecording& recording,
                                  const ArchiIdentificationOptions& options) {
  ArchiIdentification out;
  out.nominal = lumpedParameters(nominal);
  out.identified = out.nominal;
  const ArchiRegression regression = archiRegression(nominal, recording, options);
  if (!regression.problem.empty()) {
    out.problem = regression.problem;
    return out;
  }
  out.samples = static_cast<int>(regression.regressor.rows() / 3);
  BaseLeastSquaresProblem problem;
  problem.regressor = regression.regressor;
  problem.measured = regression.measured;
  problem.row_group = regression.row_group;
  problem.group_count = 3;
  const ArchiParameterVector nominal_vector = out.nominal.vector();
  // A nominal of zero (no friction assumed) still needs a size: 1 in the parameter's unit.
  problem.physical_scale =
      nominal_vector.cwiseAbs().unaryExpr([](double v) { return v > 0.0 ? v : 1.0; });
  problem.fallback = nominal_vector;
  problem.rank_tolerance = options.rank_tolerance;
  out.solution = solveBaseParameters(problem);
  out.identified = ArchiDynamicParameters::fromVector(out.solution.value);
  out.outcome = out.solution.rank == kArchiParameterCount ? ArchiIdentificationOutcome::kIdentified
                                                          : ArchiIdentificationOutcome::kPartial;
  return out;
}

double predictionErrorPercent(const ArchiRegression& regression,
                              const ArchiParameterVector& theta) {
  const Eigen::VectorXd error = regression.regressor * theta - regression.measured;
  return 100.0 * error.norm() / std::max(regression.measured.norm(), 1e-300);
}

}  // namespace nacelle::identification
