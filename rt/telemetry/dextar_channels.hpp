// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's telemetry: what its machine records each cycle (DextarRecord) and the channel each
// quantity is published as (see telemetry_channels.hpp): a new channel is a field and a line
// here. torque1..2 are the torques sent, torque_asked1..2 the multi-model law's before the
// limit; true_x, true_y the simulated plant's platform (NaN on a real robot, which has none).

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "link/channel_table.hpp"

namespace nacelle::telemetry {

struct DextarRecord {
  double q[2] = {}, q_dot[2] = {};                     ///< motor angles (rad) and speeds (rad/s)
  double x_desired[2] = {}, x[2] = {}, error[2] = {};  ///< platform (m), error = x_d − x
  double x_dot_desired[2] = {}, x_dot[2] = {}, x_ddot[2] = {};
  double applied[2] = {};  ///< torque sent (N·m)
  double torque[2] = {};   ///< the multi-model law's request before the limit (N·m)
  double eta[2] = {};
  double q_desired[2] = {}, joint_error[2] = {};  ///< rad, joint_error = q − q_d
  double delta = 0.0, sigma = 0.0;
  double epsilon = 0.0, alpha = 0.0;  ///< the multi-model blend's settings
  std::int32_t assembly_mode = 0;
  /// Where the simulated plant has the platform (m), beside the estimate x: with a compliant
  /// loop they differ. NaN where nobody knows it (a real robot).
  double x_true[2] = {std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::quiet_NaN()};

  bool knowsTruth() const noexcept { return std::isfinite(x_true[0]) && std::isfinite(x_true[1]); }
};

/// DextarRecord's channels, in the order of the segment's table (see archi_channels.hpp).
template <class Sink, class Record>
requires std::same_as<std::remove_const_t<Record>, DextarRecord>
void channelsOf(Sink& c, Record& s) {
  using K = link::ChannelKind;
  c("q1", "rad", K::kMeasured, s.q[0]);
  c("q2", "rad", K::kMeasured, s.q[1]);
  c("qdot1", "rad/s", K::kMeasured, s.q_dot[0]);
  c("qdot2", "rad/s", K::kMeasured, s.q_dot[1]);
  c("desired_x", "m", K::kDesired, s.x_desired[0]);
  c("desired_y", "m", K::kDesired, s.x_desired[1]);
  c("pose_x", "m", K::kEstimated, s.x[0]);
  c("pose_y", "m", K::kEstimated, s.x[1]);
  c("error_x", "m", K::kEstimated, s.error[0]);
  c("error_y", "m", K::kEstimated, s.error[1]);
  c("desired_velocity_x", "m/s", K::kDesired, s.x_dot_desired[0]);
  c("desired_velocity_y", "m/s", K::kDesired, s.x_dot_desired[1]);
  c("velocity_x", "m/s", K::kEstimated, s.x_dot[0]);
  c("velocity_y", "m/s", K::kEstimated, s.x_dot[1]);
  c("acceleration_x", "m/s²", K::kEstimated, s.x_ddot[0]);
  c("acceleration_y", "m/s²", K::kEstimated, s.x_ddot[1]);
  c("torque1", "N·m", K::kCommanded, s.applied[0]);
  c("torque2", "N·m", K::kCommanded, s.applied[1]);
  c("torque_asked1", "N·m", K::kCommanded, s.torque[0]);
  c("torque_asked2", "N·m", K::kCommanded, s.torque[1]);
  c("q_desired1", "rad", K::kDesired, s.q_desired[0]);
  c("q_desired2", "rad", K::kDesired, s.q_desired[1]);
  c("joint_error1", "rad", K::kEstimated, s.joint_error[0]);
  c("joint_error2", "rad", K::kEstimated, s.joint_error[1]);
  c("delta", "", K::kDiagnostic, s.delta);
  c("sigma", "", K::kDiagnostic, s.sigma);
  c("eta1", "N·m", K::kSetting, s.eta[0]);
  c("eta2", "N·m", K::kSetting, s.eta[1]);
  c("epsilon", "", K::kSetting, s.epsilon);
  c("alpha", "", K::kSetting, s.alpha);
  c("assembly_mode", "", K::kDiagnostic, s.assembly_mode);
  c("true_x", "m", K::kTruth, s.x_true[0]);
  c("true_y", "m", K::kTruth, s.x_true[1]);
}

}  // namespace nacelle::telemetry
