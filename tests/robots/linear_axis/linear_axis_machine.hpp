// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The linear axis's machine: MachineBase's states, commands, watchdog, dead-man jog and stops,
// with this robot's parts only: a PD law with the model's feed-forward, its stroke, jogs and
// moves along x (checked whole when they arrive: one axis, a few hundred instants), and its
// channels. RT thread: nothing here allocates or makes a system call.

#include "linear_axis_channels.hpp"
#include "linear_axis_config.hpp"
#include "linear_axis_drive.hpp"
#include "machine/machine_base.hpp"
#include "trajectory/cartesian_move.hpp"

namespace nacelle::linear_axis {

class LinearAxisMachine final : public machine::MachineBase {
 public:
  struct Settings {};  ///< what the RT host passes; the axis needs none beyond its config

  LinearAxisMachine(const LinearAxisConfig& config, const Settings& settings,
                    link::Segment& segment, AxisInterface& axis);

 private:
  void onJog(int client, const link::Command& c, std::int64_t now_ns, link::Reply& reply) override;
  bool admitMove(link::Reply& reply) override;
  void onJogStep(int client, const link::Command& c, link::Reply& reply) override;
  void onMoveTo(int client, const link::Command& c, link::Reply& reply) override;
  void onRunPreset(int client, const link::Command& c, std::string_view name,
                   link::Reply& reply) override;
  void onSetGains(const link::Command& c, link::Reply& reply) override;
  /// "force_limit" (N): above 0, at most the configuration's max_force.
  void onSetSettings(const link::Command& c, link::Reply& reply) override;
  void hold(const planar::Pose& pose) override;
  planar::Pose estimatePose() const override { return planar::Pose(position_, 0.0, 0.0); }

  // The cycle's steps (MachineBase::cycle's order).
  void readDrives(std::int64_t now_ns) override;
  trajectory::CartesianSetpoint nextSetpoint(std::int64_t now_ns) override;
  void control() override;
  void writeDrives() override;
  void publish(std::int64_t now_ns, const machine::CycleTiming& timing) override;
  bool inStroke(double x) const { return x >= config_.stroke_min && x <= config_.stroke_max; }
  void setGains(double natural_frequency, double damping_ratio);

  static constexpr double kJogAcceleration = 1.0;     ///< m/s²
  static constexpr double kMaxFollowingError = 0.02;  ///< m: beyond, a fault
  static constexpr double kStrokeTolerance = 0.005;   ///< m past an end: a fault

  LinearAxisConfig config_;
  AxisInterface& axis_;
  trajectory::JogGenerator jog_;
  trajectory::CartesianMove move_;
  double move_time_ = 0.0;
  double position_ = 0.0, velocity_ = 0.0, last_position_ = 0.0;
  double hold_ = 0.0;
  double kp_ = 0.0, kd_ = 0.0;
  double force_ = 0.0;
  double force_limit_ = 0.0;  ///< N: the force_limit setting
  link::TelemetrySample sample_{};
  link::Status status_{};
};

}  // namespace nacelle::linear_axis
