// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Checks a whole move before it starts: every sample of its path against reach, strokes, pair
// singularity margins, drive speeds, and the drive forces the model predicts for it under the
// strategy that will run it. The samples are an even grid and the profile's own phases
// (CheckInstants), so no phase is too short to be seen.

#include <string>

#include "distribution/force_distribution.hpp"
#include "robots/archi/archi_dynamics.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/check_instants.hpp"
#include "trajectory/excitation.hpp"

namespace nacelle::trajectory {

enum class MoveFault { kNone, kBadRequest, kPose, kDriveSpeed, kDriveForce };

struct MoveVerdict {
  MoveFault fault = MoveFault::kNone;
  double time = 0.0;                ///< s into the move of the first violation
  archi::PoseVerdict pose_verdict;  ///< for kPose
  int drive = -1;                   ///< for kDriveSpeed, kDriveForce (0–3)
  /// m/s or N. A force is the sample's raised by kBetweenSamplesAllowance: what the drive may
  /// need near that instant.
  double value = 0.0, limit = 0.0;
  const char* request_problem = "";  ///< for kBadRequest

  bool ok() const { return fault == MoveFault::kNone; }
};

/// One line: "at t = 0.132 s drive 2 needs 812 N, limit 750 N".
std::string describe(const MoveVerdict& verdict);
/// The same into `text` (truncated to `size`), without allocating: for the RT thread.
void describe(const MoveVerdict& verdict, char* text, std::size_t size);

struct MoveCheckOptions {
  /// s between the evenly spaced samples (a 2 kHz cycle); the profile's phases are sampled on
  /// top of them (CheckInstants), however short.
  double sample_period = 5e-4;
  /// Share of each drive's force and speed limit a planned move may use; the rest is left
  /// to the feedback loop.
  double force_margin = 0.9;
  double speed_margin = 1.0;
  /// m inside each stroke end: the soft limits nacelle-rt's jogs and supervisor use too.
  double stroke_margin = 2e-3;
  /// Every move is checked at no fewer even samples than this, however short (a 0.1 ms move
  /// is not two rests 54 mm apart), and no more, however long (a 600 s move is checked in a
  /// fraction of a second; its profile is smooth on that scale). Its phases add at most
  /// CheckInstants::kMaxPhaseSamples.
  int min_samples = 256;
  int max_samples = 8192;
};

/// Checks a move a slice at a time, so the RT thread can spread a long move's check over
/// several cycles instead of overrunning one. RT-safe: no allocation.
class MoveChecker {
 public:
  MoveChecker(const archi::ArchiDynamics& dynamics, MoveCheckOptions options = {})
      : dynamics_(&dynamics), workspace_(dynamics.kinematics().model()), options_(options) {}

  /// Forget any check in progress and start on `move`, to be run by `distribution`.
  void start(const CartesianMove& move, const distribution::ForceDistribution& distribution);
  /// The same for an identification excitation: its first period only, since every period
  /// repeats it exactly, at the even grid (the series is smooth: no phase to miss).
  void start(const CartesianExcitation& excitation,
             const distribution::ForceDistribution& distribution);
  /// Check up to `samples` more samples; true when the verdict is final.
  bool advance(int samples);
  bool done() const { return done_; }
  const MoveVerdict& verdict() const { return verdict_; }

 private:
  bool checkSample(double t);
  CartesianSetpoint pathAt(double t) const {
    return excitation_mode_ ? excitation_.at(t) : move_.at(t);
  }

  const archi::ArchiDynamics* dynamics_;
  archi::ArchiWorkspace workspace_;
  MoveCheckOptions options_;
  CartesianMove move_;
  CartesianExcitation excitation_;
  bool excitation_mode_ = false;
  const distribution::ForceDistribution* distribution_ = nullptr;
  CheckInstants instants_;
  bool done_ = true;
  MoveVerdict verdict_;
};

/// The first violation along the excitation, or ok (what MoveChecker finds).
MoveVerdict checkExcitation(const CartesianExcitation& excitation,
                            const archi::ArchiDynamics& dynamics,
                            const distribution::ForceDistribution& distribution,
                            const MoveCheckOptions& options = {});

/// The first violation along the move, or ok. `distribution` is the strategy that will run it.
MoveVerdict checkMove(const CartesianMove& move, const archi::ArchiDynamics& dynamics,
                      const distribution::ForceDistribution& distribution,
                      const MoveCheckOptions& options = {});

}  // namespace nacelle::trajectory
