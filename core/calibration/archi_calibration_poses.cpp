// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/archi_calibration_poses.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "linear_algebra/dense_decompositions.hpp"

#include "calibration/archi_self_calibration.hpp"
#include "robots/archi/archi_workspace.hpp"

namespace nacelle::calibration {
namespace {

using archi::ArchiModel;
using archi::Pose;

/// Uniform in [0, 1) from 53 bits: std::uniform_real_distribution's output is not specified
/// across standard libraries, and a seed must give the same poses everywhere.
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// The closure row over what it can see: offsets in the zero-mean gauge (3), L, d.
Eigen::Matrix<double, 5, 1> gaugedRow(const ArchiModel& model, const Pose& pose) {
  const Eigen::Matrix<double, 1, 6> row = loopClosureRow(model, pose);
  Eigen::Matrix<double, 5, 1> out;
  out.head<3>() = zeroMeanOffsetBasis().transpose() * row.head<4>().transpose();
  out.tail<2>() = row.tail<2>().transpose();
  return out;
}

bool insideArmMargins(const ArchiModel& model, const Pose& pose, double margin) {
  const double d = model.nacelle_half_width;
  for (const double joint_y :
       {pose.y() - d * std::sin(pose.z()), pose.y() + d * std::sin(pose.z())}) {
    const double angle = archi::ArchiWorkspace::armAngle(joint_y, model.arm_length);
    if (angle < model.min_arm_angle + margin || angle > model.max_arm_angle - margin) return false;
  }
  return true;
}

}  // namespace

CalibrationPoseSet designCalibrationPoses(const ArchiModel& model,
                                          const CalibrationPoseOptions& options) {
  CalibrationPoseSet set;
  const archi::ArchiWorkspace workspace(model);
  std::mt19937_64 rng(options.seed);

  // The box the workspace lies in: x over the strokes, y over the arm angles on the working
  // side, θ over its range (or the span asked for, centred on it).
  double x_min = model.drives[0].stroke_min, x_max = model.drives[0].stroke_max;
  for (const archi::DriveLimits& drive : model.drives) {
    x_min = std::min(x_min, drive.stroke_min);
    x_max = std::max(x_max, drive.stroke_max);
  }
  const double y_near = model.arm_length * std::sin(model.min_arm_angle);
  const double y_far = model.arm_length * std::sin(model.max_arm_angle);
  double theta_min = model.min_theta, theta_max = model.max_theta;
  if (options.theta_span > 0.0 && options.theta_span < theta_max - theta_min) {
    const double centre = 0.5 * (theta_min + theta_max);
    theta_min = centre - 0.5 * options.theta_span;
    theta_max = centre + 0.5 * options.theta_span;
  }

  std::vector<Pose> candidates;
  const int max_draws = 200 * std::max(1, options.candidates);
  while (static_cast<int>(candidates.size()) < options.candidates && set.drawn < max_draws) {
    ++set.drawn;
    const double depth = y_near + (y_far - y_near) * unit(rng);
    const Pose pose(x_min + (x_max - x_min) * unit(rng), model.working_side * depth,
                    theta_min + (theta_max - theta_min) * unit(rng));
    if (workspace.check(pose, options.stroke_margin).ok() &&
        insideArmMargins(model, pose, options.arm_angle_margin))
      candidates.push_back(pose);
  }

  // Greedy D-optimal: each pose the candidate that raises det(Σ r rᵀ) most, by the factor
  // 1 + rᵀ M⁻¹ r. The small ridge lets the first picks be compared before M has full rank.
  Eigen::Matrix<double, 5, 5> information = 1e-9 * Eigen::Matrix<double, 5, 5>::Identity();
  std::vector<Eigen::Matrix<double, 5, 1>> rows;
  rows.reserve(candidates.size());
  for (const Pose& pose : candidates) rows.push_back(gaugedRow(model, pose));
  std::vector<bool> taken(candidates.size(), false);
  for (int k = 0; k < options.count; ++k) {
    const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> factor(information);
    int best = -1;
    double best_gain = -1.0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (taken[c]) continue;
      const double gain = rows[c].dot(factor.solve(rows[c]));
      if (gain > best_gain) {
        best_gain = gain;
        best = static_cast<int>(c);
      }
    }
    if (best < 0) break;
    taken[static_cast<std::size_t>(best)] = true;
    information +=
        rows[static_cast<std::size_t>(best)] * rows[static_cast<std::size_t>(best)].transpose();
    set.poses.push_back(candidates[static_cast<std::size_t>(best)]);
  }
  std::sort(set.poses.begin(), set.poses.end(),
            [](const Pose& a, const Pose& b) { return a.z() < b.z(); });

  Eigen::MatrixXd stacked(static_cast<Eigen::Index>(set.poses.size()), 5);
  for (std::size_t k = 0; k < set.poses.size(); ++k)
    stacked.row(static_cast<Eigen::Index>(k)) = gaugedRow(model, set.poses[k]).transpose();
  set.singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(stacked).singularValues();
  return set;
}

}  // namespace nacelle::calibration
