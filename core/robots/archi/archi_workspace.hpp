// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Which nacelle poses ARCHI may be sent to, and why a pose is refused.
//
// A verdict is a plain value (no strings) so the real-time supervisor can use it; describe()
// turns it into words outside the RT path.

#include <cmath>

#include <string>

#include "robots/archi/archi_kinematics.hpp"

namespace nacelle::archi {

enum class PoseFault {
  kNone,
  kNotFinite,        ///< a coordinate is NaN or infinite
  kThetaRange,       ///< θ outside its configured range
  kUnreachable,      ///< an arm cannot reach its joint point: |y_B| ≥ L
  kWrongSide,        ///< a joint point is on the other side of the rails than the working side
  kNearFlatArm,      ///< an arm within the margin of lying on its rail (y_B → 0)
  kNearVerticalArm,  ///< an arm within the margin of standing vertical (|y_B| → L)
  kOutOfStroke,      ///< a carriage would leave its stroke
};

struct PoseVerdict {
  PoseFault fault = PoseFault::kNone;
  int index = -1;      ///< pair (0: B12, 1: B34) or drive (0–3) concerned, -1 if none
  double value = 0.0;  ///< the offending quantity (m or rad, see describe())
  double limit = 0.0;  ///< the limit it broke

  bool ok() const { return fault == PoseFault::kNone; }
};

class ArchiWorkspace {
 public:
  explicit ArchiWorkspace(const ArchiModel& model)
      : kinematics_(model),
        sin_min_arm_angle_(std::sin(model.min_arm_angle)),
        sin_max_arm_angle_(std::sin(model.max_arm_angle)) {}

  /// First reason this pose cannot be used, in the order the checks above list them. The
  /// strokes are shrunk by `stroke_margin` (m) at each end: the soft limits.
  PoseVerdict check(const Pose& pose, double stroke_margin = 0.0) const;
  /// The same with cos θ and sin θ of the pose already computed (a move check's sample needs
  /// them for its Jacobians too).
  PoseVerdict check(const Pose& pose, double stroke_margin, double cos_theta,
                    double sin_theta) const;

  /// How far `pose` lies beyond the soft limits (m): the largest overshoot of a carriage past
  /// its soft stroke, or of an arm past its angle margin (times the arm length); 0 inside,
  /// +inf where no jog can lead back (unreachable, wrong side, not finite).
  double softLimitExcess(const Pose& pose, double stroke_margin) const;

  /// Arm angle from its rail (rad) of each pair, as the singularity margins measure it.
  static double armAngle(double joint_y, double arm_length);

 private:
  ArchiKinematics kinematics_;
  // The arm-angle margins as |y_B|/L: a comparison where asin of every joint point cost more
  // than the rest of a move check's sample.
  double sin_min_arm_angle_, sin_max_arm_angle_;
};

/// One line saying what is wrong with the pose, e.g. "drive 3 at 0.9500 m leaves its stroke
/// (limit 0.9500 m)".
std::string describe(const PoseVerdict& verdict);
/// The same into `text` (truncated to `size`), without allocating: for the RT thread.
void describe(const PoseVerdict& verdict, char* text, std::size_t size);

}  // namespace nacelle::archi
