// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/five_bar_identification.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "identification/five_bar_regressor.hpp"
#include "identification/recording_check.hpp"
#include "identification/zero_phase_derivatives.hpp"

namespace nacelle::identification {
FiveBarRegression fiveBarRegression(const five_bar::FiveBarModel& model,
                                    const FiveBarRecording& recording,
                                    const FiveBarIdentificationOptions& options) {
  FiveBarRegression out;
  out.problem = checkRecording(recording.period, recording.time, recording.position,
                               recording.torque, options.edge, "torques");
  if (!out.problem.empty()) return out;
  const auto n = static_cast<Eigen::Index>(recording.time.size());
  Eigen::MatrixXd angles(n, 2);
  for (Eigen::Index k = 0; k < n; ++k)
    angles.row(k) = recording.position[static_cast<std::size_t>(k)].transpose();
  const double rate = 1.0 / recording.period;
  const Eigen::MatrixXd smooth = zeroPhaseLowPass(angles, options.cutoff, rate);
  Eigen::MatrixXd velocity, acceleration;
  centralDifferences(smooth, recording.period, velocity, acceleration);

  // One row a sample: column 2p + m holds parameter p's column of motor m's equation, the last
  // two the torques. A sample in the singular zone holds the last valid row, so that the
  // filter stays bounded; the samples its filtered values reach are then left out below.
  const five_bar::FiveBarKinematics kinematics(model);
  constexpr int kChannels = 2 * kFiveBarParameterCount + 2;
  Eigen::MatrixXd channels = Eigen::MatrixXd::Zero(n, kChannels);
  std::vector<bool> singular(static_cast<std::size_t>(n), false);
  FiveBarRegressorRows w = FiveBarRegressorRows::Zero();
  for (Eigen::Index k = 0; k < n; ++k) {
    const five_bar::Joints q = smooth.row(k).transpose();
    five_bar::Point c;
    if (!kinematics.forward(q, recording.assembly_mode, c)) {
      out.problem = "no platform pose fits the angles at sample " + std::to_string(k);
      return out;
    }
    const bool ok = fiveBarRegressorRows(kinematics, c, q, velocity.row(k).transpose(),
                                         acceleration.row(k).transpose(), options.coulomb_width,
                                         options.min_delta, w);
    singular[static_cast<std::size_t>(k)] = !ok;
    if (!ok && k > 0) {
      channels.row(k) = channels.row(k - 1);
      continue;
    }
    channels.row(k).head<2 * kFiveBarParameterCount>() = w.reshaped().transpose();
    // A command holds from its cycle to the next (zero-order hold), so it acts half a period
    // after the angles read with it: the torque at the angles' instant is the mean of the two
    // commands around it. Without it the lag, I q⃛ h/2 = −I ω² q̇ h/2 on a harmonic, takes
    // 20–40 % off the viscous friction in the tests' runs.
    const std::size_t before = k > 0 ? static_cast<std::size_t>(k - 1) : 0;
    channels.row(k).tail<2>() =
        0.5 *
        (recording.torque[before] + recording.torque[static_cast<std::size_t>(k)]).transpose();
  }
  const Eigen::MatrixXd filtered = zeroPhaseLowPass(channels, options.decimation_cutoff, rate);

  // Three time constants of the decimation filter each side of a singular sample.
  const auto guard = static_cast<Eigen::Index>(std::ceil(0.5 * rate / options.decimation_cutoff));
  std::vector<bool> unusable(static_cast<std::size_t>(n), false);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!singular[static_cast<std::size_t>(k)]) continue;
    ++out.excluded;
    for (Eigen::Index m = std::max<Eigen::Index>(0, k - guard); m < std::min(n, k + guard + 1); ++m)
      unusable[static_cast<std::size_t>(m)] = true;
  }
  const auto edge = static_cast<Eigen::Index>(std::ceil(options.edge * rate));
  std::vector<Eigen::Index> kept;
  for (Eigen::Index k = edge; k < n - edge; k += std::max(1, options.decimation))
    if (!unusable[static_cast<std::size_t>(k)]) kept.push_back(k);
  std::vector<std::pair<Eigen::Index, int>> rows;  // (sample, motor)
  for (Eigen::Index k : kept)
    for (int m = 0; m < 2; ++m)
      if (std::abs(velocity(k, m)) >= options.min_speed) rows.emplace_back(k, m);
  const auto count = static_cast<Eigen::Index>(rows.size());
  out.regressor.resize(count, kFiveBarParameterCount);
  out.measured.resize(count);
  out.row_group.resize(count);
  for (Eigen::Index r = 0; r < count; ++r) {
    const auto [k, m] = rows[static_cast<std::size_t>(r)];
    for (int p = 0; p < kFiveBarParameterCount; ++p) out.regressor(r, p) = filtered(k, 2 * p + m);
    out.measured[r] = filtered(k, 2 * kFiveBarParameterCount + m);
    out.row_group[r] = m;
  }
  if (kept.size() < 2 * kFiveBarParameterCount)
    out.problem = "fewer than " + std::to_string(2 * kFiveBarParameterCount) +
                  " samples outside the singular zone";
  else if (count < 2 * kFiveBarParameterCount)
    out.problem = "the motors hardly move (fewer than " +
                  std::to_string(2 * kFiveBarParameterCount) + " equations above " +
                  std::to_string(options.min_speed) + " rad/s)";
  return out;
}

FiveBarIdentification identifyFiveBar(const five_bar::FiveBarModel& model,
                                      const FiveBarParameterVector& nominal,
                                      const FiveBarRecording& recording,
                                      const FiveBarIdentificationOptions& options) {
  FiveBarIdentification out;
  out.nominal = nominal;
  out.identified = nominal;
  const FiveBarRegression regression = fiveBarRegression(model, recording, options);
  out.excluded = regression.excluded;
  if (!regression.problem.empty()) {
    out.problem = regression.problem;
    return out;
  }
  out.samples = static_cast<int>(regression.regressor.rows());
  BaseLeastSquaresProblem problem;
  problem.regressor = regression.regressor;
  problem.measured = regression.measured;
  problem.row_group = regression.row_group;
  problem.group_count = 2;
  // A nominal of zero (the paper's model has no viscous friction) still needs a size: a
  // hundredth of the unit, 0.1 N·m at 10 rad/s.
  problem.physical_scale =
      nominal.cwiseAbs().unaryExpr([](double v) { return v > 0.0 ? v : 1e-2; });
  problem.fallback = nominal;
  problem.rank_tolerance = options.rank_tolerance;
  out.solution = solveBaseParameters(problem);
  // A friction cannot be negative: one the unconstrained fit puts below zero is held at 0 and
  // the rest fitted again without it (the least squares under the bound, one active constraint
  // at a time), so that a motor without viscous friction is identified as one.
  out.held_at_zero.assign(kFiveBarParameterCount, false);
  for (int round = 0; round < 4; ++round) {
    bool held = false;
    for (const int first : {kMotorCoulomb, kMotorViscous})
      for (int i = 0; i < 2; ++i) {
        const int p = first + i;
        if (out.held_at_zero[static_cast<std::size_t>(p)] || !out.solution.base[p] ||
            !(out.solution.value[p] < 0.0))
          continue;
        out.held_at_zero[static_cast<std::size_t>(p)] = true;
        problem.regressor.col(p).setZero();
        problem.fallback[p] = 0.0;
        held = true;
      }
    if (!held) break;
    out.solution = solveBaseParameters(problem);
  }
  int seen = out.solution.rank;
  for (int p = 0; p < kFiveBarParameterCount; ++p)
    if (out.held_at_zero[static_cast<std::size_t>(p)]) {
      out.solution.value[p] = 0.0;
      out.solution.base[p] = true;  // seen: the run tells it is none
      ++seen;
    }
  out.identified = out.solution.value;
  out.outcome = seen == kFiveBarParameterCount ? FiveBarIdentificationOutcome::kIdentified
                                               : FiveBarIdentificationOutcome::kPartial;
  return out;
}

double predictionErrorPercent(const FiveBarRegression& regression,
                              const FiveBarParameterVector& theta) {
  const Eigen::VectorXd error = regression.regressor * theta - regression.measured;
  return 100.0 * error.norm() / std::max(regression.measured.norm(), 1e-300);
}

}  // namespace nacelle::identification
