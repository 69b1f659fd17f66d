// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Where a DexTAR move may go and what it may ask of the motors: reach, a margin from the
// Type 1 (leg) singularities, the singular zone |δ| < αε around the Type 2 one (only the
// crossing enters it), the assembly mode the robot is in, and 90 % of the torque limit along
// the path by the general model's inverse dynamics, at an even grid and the profile's own
// phases (CheckInstants). nacelle-rt checks every move with it; the program preview checks
// programs with it. RT-safe: no allocation.

#include <cstddef>

#include "control/five_bar_controller.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/check_instants.hpp"
#include "trajectory/excitation.hpp"

namespace nacelle::trajectory {

struct FiveBarCheckLimits {
  double type1_margin = 0.1;  ///< of FiveBarKinematics::type1Measure
  double zone = 0.2;          ///< |δ| the path must keep (αε)
  double torque_share = 0.9;  ///< of the torque limit a planned move may use
  /// Evenly spaced intervals along each move; the profile's phases are sampled on top of
  /// them, however short (at most CheckInstants::kMaxPhaseSamples more).
  int samples = 200;
};

/// The |δ| a move from `c` must keep: the zone, or less if `c` itself is already inside it
/// (a robot stopped in the zone may leave it, never go deeper).
double fiveBarMinDelta(const five_bar::FiveBarKinematics& kinematics, const five_bar::Point& c,
                       double zone);

/// True if `c` is allowed in assembly mode `mode` keeping |δ| ≥ `min_delta`; else false and
/// why in `why`.
bool fiveBarPoseAllowed(const five_bar::FiveBarKinematics& kinematics, const five_bar::Point& c,
                        double min_delta, int mode, double type1_margin, char* why,
                        std::size_t size);

enum class FiveBarMoveFault { kNone, kPose, kTorque, kSpeed };

/// The first violation of `move` for a robot in `mode` (kPose: where it goes; kTorque: what it
/// asks): what in `why`, when (s into the move) in `fail_time`; kNone when allowed. A sampled
/// torque is raised by kBetweenSamplesAllowance before it is compared with the limit.
/// `peak_torque` (N·m) and `peak_motor` (0, 1) get the largest torque the samples ask.
FiveBarMoveFault checkFiveBarMove(const control::FiveBarController& controller,
                                  const CartesianMove& move, int mode,
                                  const FiveBarCheckLimits& limits, char* why, std::size_t size,
                                  double* fail_time, double* peak_torque = nullptr,
                                  int* peak_motor = nullptr);

/// The same for an identification excitation, over its first period (every period repeats it)
/// at max(limits.samples, 64 H) even instants (its series is smooth: no phase to miss, and 64
/// samples a cycle of its highest harmonic leave a peak at most 0.12 % above the nearest
/// sample), and (kSpeed) each motor's speed within `max_motor_speed` (rad/s), which the
/// supervisor would trip on.
FiveBarMoveFault checkFiveBarExcitation(const control::FiveBarController& controller,
                                        const FiveBarExcitation& excitation, int mode,
                                        const FiveBarCheckLimits& limits, double max_motor_speed,
                                        char* why, std::size_t size, double* fail_time);

/// The same checks a slice at a time, so that nacelle-rt spreads one over several cycles (a
/// whole check in one cycle took 107 µs of DexTAR's 1 ms period, an excitation's up to 237 µs:
/// several times that on a slow host). start() one, then advance(n) checks n instants a call
/// until done(); verdict() is what checkFiveBarMove or checkFiveBarExcitation would return.
/// Holds a reference to the controller it was started with. RT-safe: no allocation.
class FiveBarMoveChecker {
 public:
  struct Verdict {
    FiveBarMoveFault fault = FiveBarMoveFault::kNone;
    double fail_time = 0.0;    ///< s into the move (the excitation's period) of the violation
    double peak_torque = 0.0;  ///< N·m, the largest a move's samples ask (kNone only)
    int peak_motor = 0;
    char why[240] = {};
    bool ok() const { return fault == FiveBarMoveFault::kNone; }
  };

  void start(const control::FiveBarController& controller, const CartesianMove& move, int mode,
             const FiveBarCheckLimits& limits);
  void start(const control::FiveBarController& controller, const FiveBarExcitation& excitation,
             int mode, const FiveBarCheckLimits& limits, double max_motor_speed);
  /// Checks up to `samples` more instants; true once the verdict is known.
  bool advance(int samples);
  bool done() const { return stage_ == Stage::kDone; }
  const Verdict& verdict() const { return verdict_; }

 private:
  enum class Stage { kPoses, kTorques, kExcitation, kDone };
  bool checkPose(int n);
  bool checkTorque(double t);
  bool checkExcitation(int n);
  void finish(FiveBarMoveFault fault, double t);

  const control::FiveBarController* controller_ = nullptr;
  CartesianMove move_;
  FiveBarExcitation excitation_;
  FiveBarCheckLimits limits_;
  CheckInstants instants_;
  Stage stage_ = Stage::kDone;
  int mode_ = 1;
  int next_ = 0;     ///< the next grid sample (poses, excitation)
  int samples_ = 0;  ///< the grid's intervals
  double min_delta_ = 0.0;
  double max_motor_speed_ = 0.0;
  Verdict verdict_;
};

}  // namespace nacelle::trajectory
