// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's telemetry: what its machine records each cycle (ArchiRecord) and the channel each
// quantity is published as (see telemetry_channels.hpp): a new channel is a field and a line
// here. Names are those of the console's recordings; "null1..4" are the applied strategy's
// null-space projection, "F_<strategy>_i" every strategy's forces, solved each cycle for the
// comparison. A client reads the record back by name (ChannelReader<ArchiRecord>).

#include <concepts>
#include <cstdint>
#include <type_traits>

#include "link/channel_table.hpp"

namespace nacelle::telemetry {

struct ArchiRecord {
  std::uint32_t strategy = 0;  ///< distribution::Strategy applied
  double blend = 1.0;
  double q[4] = {}, q_dot[4] = {};  ///< measured drive positions (m) and velocities (m/s)
  double x_desired[3] = {}, x[3] = {}, error[3] = {};
  double x_dot_desired[3] = {}, x_dot[3] = {}, x_ddot[3] = {};
  double wrench[3] = {};
  double applied[4] = {};             ///< force commands sent (N)
  double strategy_forces[3][4] = {};  ///< by Strategy
  double strategy_null[3][4] = {};    ///< null-space projection of each
  double strategy_max_abs[3] = {}, strategy_norm2[3] = {}, strategy_lambda[3] = {};
  double fk_residual = 0.0;          ///< m
  double preload = 0.0;              ///< N, two-arm-like's internal force
  std::uint32_t comparison_run = 0;  ///< k + 1 while run k of a comparison is measured, else 0
};

/// ArchiRecord's channels, in the order of the segment's table. `s` const: the machine
/// publishes; not const: a ChannelReader fills its fields back (computed values are skipped).
template <class Sink, class Record>
requires std::same_as<std::remove_const_t<Record>, ArchiRecord>
void channelsOf(Sink& c, Record& s) {
  using K = link::ChannelKind;
  const std::uint32_t applied = s.strategy % 3;
  c("q1", "m", K::kMeasured, s.q[0]);
  c("q2", "m", K::kMeasured, s.q[1]);
  c("q3", "m", K::kMeasured, s.q[2]);
  c("q4", "m", K::kMeasured, s.q[3]);
  c("qdot1", "m/s", K::kMeasured, s.q_dot[0]);
  c("qdot2", "m/s", K::kMeasured, s.q_dot[1]);
  c("qdot3", "m/s", K::kMeasured, s.q_dot[2]);
  c("qdot4", "m/s", K::kMeasured, s.q_dot[3]);
  c("desired_x", "m", K::kDesired, s.x_desired[0]);
  c("desired_y", "m", K::kDesired, s.x_desired[1]);
  c("desired_theta", "rad", K::kDesired, s.x_desired[2]);
  c("pose_x", "m", K::kEstimated, s.x[0]);
  c("pose_y", "m", K::kEstimated, s.x[1]);
  c("pose_theta", "rad", K::kEstimated, s.x[2]);
  c("error_x", "m", K::kEstimated, s.error[0]);
  c("error_y", "m", K::kEstimated, s.error[1]);
  c("error_theta", "rad", K::kEstimated, s.error[2]);
  c("desired_velocity_x", "m/s", K::kDesired, s.x_dot_desired[0]);
  c("desired_velocity_y", "m/s", K::kDesired, s.x_dot_desired[1]);
  c("desired_velocity_theta", "rad/s", K::kDesired, s.x_dot_desired[2]);
  c("velocity_x", "m/s", K::kEstimated, s.x_dot[0]);
  c("velocity_y", "m/s", K::kEstimated, s.x_dot[1]);
  c("velocity_theta", "rad/s", K::kEstimated, s.x_dot[2]);
  c("acceleration_x", "m/s²", K::kEstimated, s.x_ddot[0]);
  c("acceleration_y", "m/s²", K::kEstimated, s.x_ddot[1]);
  c("acceleration_theta", "rad/s²", K::kEstimated, s.x_ddot[2]);
  c("wrench_fx", "N", K::kCommanded, s.wrench[0]);
  c("wrench_fy", "N", K::kCommanded, s.wrench[1]);
  c("wrench_mz", "N·m", K::kCommanded, s.wrench[2]);
  c("F1", "N", K::kCommanded, s.applied[0]);
  c("F2", "N", K::kCommanded, s.applied[1]);
  c("F3", "N", K::kCommanded, s.applied[2]);
  c("F4", "N", K::kCommanded, s.applied[3]);
  c("null1", "N", K::kCommanded, double{s.strategy_null[applied][0]});
  c("null2", "N", K::kCommanded, double{s.strategy_null[applied][1]});
  c("null3", "N", K::kCommanded, double{s.strategy_null[applied][2]});
  c("null4", "N", K::kCommanded, double{s.strategy_null[applied][3]});
  c("F_two-arm_1", "N", K::kCommanded, s.strategy_forces[0][0]);
  c("F_two-arm_2", "N", K::kCommanded, s.strategy_forces[0][1]);
  c("F_two-arm_3", "N", K::kCommanded, s.strategy_forces[0][2]);
  c("F_two-arm_4", "N", K::kCommanded, s.strategy_forces[0][3]);
  c("F_min-2_1", "N", K::kCommanded, s.strategy_forces[1][0]);
  c("F_min-2_2", "N", K::kCommanded, s.strategy_forces[1][1]);
  c("F_min-2_3", "N", K::kCommanded, s.strategy_forces[1][2]);
  c("F_min-2_4", "N", K::kCommanded, s.strategy_forces[1][3]);
  c("F_min-inf_1", "N", K::kCommanded, s.strategy_forces[2][0]);
  c("F_min-inf_2", "N", K::kCommanded, s.strategy_forces[2][1]);
  c("F_min-inf_3", "N", K::kCommanded, s.strategy_forces[2][2]);
  c("F_min-inf_4", "N", K::kCommanded, s.strategy_forces[2][3]);
  c("null_two-arm_1", "N", K::kCommanded, s.strategy_null[0][0]);
  c("null_two-arm_2", "N", K::kCommanded, s.strategy_null[0][1]);
  c("null_two-arm_3", "N", K::kCommanded, s.strategy_null[0][2]);
  c("null_two-arm_4", "N", K::kCommanded, s.strategy_null[0][3]);
  c("null_min-2_1", "N", K::kCommanded, s.strategy_null[1][0]);
  c("null_min-2_2", "N", K::kCommanded, s.strategy_null[1][1]);
  c("null_min-2_3", "N", K::kCommanded, s.strategy_null[1][2]);
  c("null_min-2_4", "N", K::kCommanded, s.strategy_null[1][3]);
  c("null_min-inf_1", "N", K::kCommanded, s.strategy_null[2][0]);
  c("null_min-inf_2", "N", K::kCommanded, s.strategy_null[2][1]);
  c("null_min-inf_3", "N", K::kCommanded, s.strategy_null[2][2]);
  c("null_min-inf_4", "N", K::kCommanded, s.strategy_null[2][3]);
  c("lambda_two-arm", "N", K::kCommanded, s.strategy_lambda[0]);
  c("lambda_min-2", "N", K::kCommanded, s.strategy_lambda[1]);
  c("lambda_min-inf", "N", K::kCommanded, s.strategy_lambda[2]);
  c("max_two-arm", "N", K::kCommanded, s.strategy_max_abs[0]);
  c("max_min-2", "N", K::kCommanded, s.strategy_max_abs[1]);
  c("max_min-inf", "N", K::kCommanded, s.strategy_max_abs[2]);
  c("norm2_two-arm", "N", K::kCommanded, s.strategy_norm2[0]);
  c("norm2_min-2", "N", K::kCommanded, s.strategy_norm2[1]);
  c("norm2_min-inf", "N", K::kCommanded, s.strategy_norm2[2]);
  c("strategy", "", K::kSetting, s.strategy);
  c("preload", "N", K::kSetting, s.preload);
  c("blend", "", K::kDiagnostic, s.blend);
  c("fk_residual", "m", K::kDiagnostic, s.fk_residual);
  c("comparison_run", "", K::kDiagnostic, s.comparison_run);
}

}  // namespace nacelle::telemetry
