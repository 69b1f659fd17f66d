// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's comparison experiment (kRunExperiment "strategy-comparison"): one move run once per
// strategy, back to its start between runs, each measured run's figures kept (the paper's table).
// An experiment the machine hosts, not machine code: it decides what runs next and measures what
// ran; its Host (ArchiMachine) checks and runs the moves on its controller. RT thread: no
// allocation.

#include <array>
#include <cstdint>

#include "control/archi_controller.hpp"
#include "distribution/force_figures.hpp"
#include "drives/drive_interface.hpp"
#include "link/link_layout.hpp"
#include "telemetry/comparison_report.hpp"
#include "trajectory/cartesian_move.hpp"

namespace nacelle::machine {

class StrategyComparison {
 public:
  /// What the comparison asks of the machine that hosts it.
  class Host {
   public:
    /// Applies `strategy` (at rest: blend_time 0).
    virtual void selectComparisonStrategy(distribution::Strategy strategy, double blend_time) = 0;
    /// Checks and then starts `move` (with an approach to its start if the robot is elsewhere)
    /// for `client`'s command `id`: the index of `move` among the pieces started.
    virtual int startComparisonMove(int client, std::uint64_t id,
                                    const trajectory::CartesianMove& move) = 0;
    /// Checks and starts a move back to `start`, if the robot is not there.
    virtual void returnForComparison(int client, std::uint64_t id, const archi::Pose& start) = 0;
    /// An event of the comparison's, for the log.
    virtual void comparisonEvent(link::EventLevel level, const char* text) = 0;

   protected:
    ~Host() = default;
  };

  /// A new comparison of `move` from `start` (where the robot holds), for `client`'s command
  /// `id`; `original` is the strategy restored at its end.
  void start(int client, std::uint32_t generation, std::uint64_t id,
             const trajectory::CartesianMove& move, const archi::Pose& start,
             distribution::Strategy original);
  bool active() const { return active_; }
  int client() const { return client_; }
  std::uint32_t generation() const { return generation_; }

  /// Once a cycle while the machine is enabled and checks nothing: the next run, the way
  /// back, or the end. `hold` is where the robot holds.
  void advance(Host& host, const archi::Pose& hold);
  /// Once a cycle: measures the cycle if the measured move runs (`trajectory`: a trajectory
  /// runs, its piece `piece`). `acceleration` is the filtered estimate's (m/s², rad/s²).
  void measure(bool trajectory, int piece, const drives::DriveReadout& readout,
               const control::ControlOutput& out, const archi::Pose& acceleration);
  /// Ends it as failed, saying `why`; the original strategy back over `blend_time`.
  void fail(Host& host, const char* why, const archi::Pose& hold, double blend_time);

  /// Measuring run k: k + 1, else 0 (TelemetrySample's comparison_run channel).
  std::uint32_t measuringRun() const {
    return measuring_ ? static_cast<std::uint32_t>(run_ + 1) : 0u;
  }
  /// What it has measured so far (the report's values: Status::experiment).
  const telemetry::ComparisonReport& report() const { return report_; }
  /// The status block's experiment: its progress and its report's values. The block must be
  /// the same one each call (the machine's): an ended report is written once.
  void fillStatus(link::Status& st) const;

 private:
  bool active_ = false;
  int run_ = 0, phase_ = 0, measure_index_ = 0, client_ = -1;
  std::uint32_t generation_ = 0;
  std::uint64_t id_ = 0;
  trajectory::CartesianMove move_;
  archi::Pose start_ = archi::Pose::Zero();
  distribution::Strategy original_ = distribution::Strategy::kMinEuclideanNorm;
  distribution::ForceFigures<4> forces_;  ///< of the measured run
  bool measuring_ = false;
  link::ExperimentState state_ = link::ExperimentState::kNone;
  telemetry::ComparisonReport report_{};
  int runs_done_ = 0;
  char text_[link::kTextSize] = {};
  /// The ended comparison's report is in the status block already (fillStatus()).
  mutable bool published_ = false;
};

}  // namespace nacelle::machine
