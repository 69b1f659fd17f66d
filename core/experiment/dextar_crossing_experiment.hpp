// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's singularity crossing on virtual time (paper seeds/002, section 4): the controller of
// nacelle-rt at 1 kHz driving the constrained five-bar plant along the crossing trajectory,
// every cycle recorded, and the figures an operator asks of a crossing: did it cross and come
// back, how far did the joints lag, how long were the motors saturated.

#include <array>
#include <vector>

#include "control/five_bar_controller.hpp"
#include "plant/five_bar_plant.hpp"
#include "trajectory/crossing_trajectory.hpp"

namespace nacelle::experiment {

struct CrossingSample {
  double time = 0.0;                          ///< s
  five_bar::Point desired, actual, estimate;  ///< x_d, x (plant truth), x̂ (controller)
  five_bar::Joints q_desired, q;              ///< rad, q the plant's truth
  five_bar::Joints error;                     ///< q − q_d (rad), truth
  five_bar::Joints torque;                    ///< τ_f requested (N·m)
  five_bar::Joints applied;                   ///< after the ±limit
  five_bar::Joints tau_general, tau_cancelling;
  double delta = 0.0;           ///< true δ (its sign the true assembly mode)
  double delta_estimate = 0.0;  ///< the controller's
  double sigma = 0.0;
  /// Signed distance of C from the line through the elbows (m): the true platform's, and the
  /// estimate's (from the measured angles). With a compliant loop they differ.
  double line_distance = 0.0, line_distance_estimate = 0.0;
  five_bar::Joints chain_tension = five_bar::Joints::Zero();  ///< N, negative: compression
  int assembly_mode = 1, assembly_mode_estimate = 1;
  bool saturated = false;
  bool coasting = false;  ///< the controller's mode tracker coasting across the line
};

struct CrossingSummary {
  bool crossed = false;  ///< ≥ 2 mode changes and back in the starting assembly mode
  int assembly_mode_changes = 0;
  double max_joint_error_deg = 0.0;    ///< max over joints and time of |q − q_d|
  double final_joint_error_deg = 0.0;  ///< at the end of the settle time
  double max_position_error_mm = 0.0;  ///< |x − x_d|, truth
  double saturated_ms = 0.0;           ///< time with some motor at its limit
  double max_abs_torque = 0.0;         ///< of τ_f as requested (N·m)
  double min_abs_delta = 0.0;          ///< of the true δ
  double crossing_speed = 0.0;         ///< of the trajectory at the first crossing (m/s)
  int mode_estimate_errors = 0;        ///< cycles where the tracked mode was not the true one
  /// The controller's tracked assembly mode was the true one throughout (on every cycle with
  /// the true |δ| beyond the hysteresis, where a mode is defined).
  bool mode_tracking_matched = true;
  double longest_mode_mismatch_ms = 0.0;       ///< the longest run of those cycles
  double min_line_distance_mm = 0.0;           ///< of the true platform from the singular line
  double min_line_distance_estimate_mm = 0.0;  ///< of the estimate
  double max_estimate_error_mm = 0.0;          ///< |x̂ − x|
  double max_chain_compression = 0.0;          ///< N, 0 for rigid links
  bool plant_healthy = true;                   ///< false: the plant met a Type 1 singularity or NaN
};

struct CrossingRun {
  std::vector<CrossingSample> samples;
  CrossingSummary summary;
  std::array<double, 2> planned_crossings{};  ///< s, when the trajectory passes the singular point
};

struct CrossingSettings {
  five_bar::Point start{0.0, 0.15}, turn{0.0, 0.02};  ///< P0 and Pf (m)
  double crossing_time = 0.3;  ///< s, first crossing; the second at duration − crossing_time
  double duration = 0.8;       ///< s, P0 → Pf → P0
  double settle_time = 0.2;    ///< s recorded after the trajectory ends
  five_bar::Joints eta = five_bar::Joints::Zero();  ///< overconstraint (eq. 12), N·m
  /// |δ| beyond which an assembly-mode change counts (so jitter on the line is not counted).
  double mode_hysteresis = 0.01;
};

/// Crosses at the model's axis singular point. `plant` is the simulated robot (mismatch
/// already applied), `control` the controller's identified model and gains.
CrossingRun runCrossing(const five_bar::FiveBarModel& model,
                        const control::FiveBarControlSettings& control,
                        const plant::FiveBarPlantParameters& plant,
                        const CrossingSettings& settings);

CrossingSummary summarise(const std::vector<CrossingSample>& samples, double period,
                          double mode_hysteresis);

}  // namespace nacelle::experiment
