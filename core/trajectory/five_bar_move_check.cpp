// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/five_bar_move_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nacelle::trajectory {

using five_bar::Joints;
using five_bar::Point;

double fiveBarMinDelta(const five_bar::FiveBarKinematics& k, const Point& c, double zone) {
  Joints q;
  if (!k.inverse(c, q)) return zone;
  return std::min(zone, std::abs(k.delta(c, q)) - 1e-9);
}

bool fiveBarPoseAllowed(const five_bar::FiveBarKinematics& k, const Point& c, double min_delta,
                        int mode, double type1_margin, char* why, std::size_t size) {
  Joints q;
  if (!c.allFinite() || !k.inverse(c, q)) {
    std::snprintf(why, size, "(%.4f, %.4f) m is out of reach", c.x(), c.y());
    return false;
  }
  if (k.type1Measure(c, q) < type1_margin) {
    std::snprintf(why, size, "(%.4f, %.4f) m is near a Type 1 (leg) singularity", c.x(), c.y());
    return false;
  }
  const double delta = k.delta(c, q);
  if (std::abs(delta) < min_delta) {
    std::snprintf(why, size,
                  "(%.4f, %.4f) m is in the singular zone (|delta| %.3f < %.3f): only the "
                  "crossing preset goes there",
                  c.x(), c.y(), std::abs(delta), min_delta);
    return false;
  }
  if ((delta > 0 ? 1 : -1) != mode) {
    std::snprintf(why, size,
                  "(%.4f, %.4f) m is in the other assembly mode: only a crossing gets there", c.x(),
                  c.y());
    return false;
  }
  return true;
}

FiveBarMoveFault checkFiveBarMove(const control::FiveBarController& controller,
                                  const CartesianMove& move, int mode,
                                  const FiveBarCheckLimits& limits, char* why, std::size_t size,
                                  double* fail_time, double* peak_torque, int* peak_motor) {
  const five_bar::FiveBarKinematics& k = controller.kinematics();
  const auto point = [](const archi::Pose& p) { return Point(p.x(), p.y()); };
  const double min_delta = fiveBarMinDelta(k, point(move.from()), limits.zone);
  const double limit = controller.settings().torque_limit;
  // Where it goes first, then what it asks of the motors: a target out of reach is reported as
  // such, not as the torque of the stretched legs on the way there. Poses on the even grid
  // alone: a short phase changes what the move asks of the motors, not where it goes (two grid
  // samples are at most ṡ_max·T/N ≤ 2/N of the segment apart, whatever the phases).
  for (int n = 0; n <= limits.samples; ++n) {
    const double t = move.duration() * n / limits.samples;
    if (!fiveBarPoseAllowed(k, point(move.at(t).pose), min_delta, mode, limits.type1_margin, why,
                            size)) {
      *fail_time = t;
      return FiveBarMoveFault::kPose;
    }
  }
  // A sine-ramp whose t_a underflows to nothing jumps to its cruise speed: no instant shows
  // the acceleration, which no motor could give.
  if (!(move.profile().peakAccelerationInstants()[0] > 0.0)) {
    std::snprintf(why, size, "the acceleration phase is too short to have a single instant");
    *fail_time = 0.0;
    return FiveBarMoveFault::kTorque;
  }
  double peak = 0.0;
  int motor = 0;
  double t = 0.0;
  for (CheckInstants instants(move.profile(), limits.samples); instants.next(t);) {
    const CartesianSetpoint s = move.at(t);
    Joints torque = Joints::Zero();
    const bool solved = controller.inverseDynamics(
        control::FiveBarDesired{point(s.pose), point(s.velocity), point(s.acceleration)}, torque);
    const double need = torque.cwiseAbs().maxCoeff();
    // Raised by what a peak can rise between two samples; not-within rather than beyond, and
    // finite, since an acceleration that overflowed makes NaNs, which are beyond no limit.
    const double bound = kBetweenSamplesAllowance * need;
    if (!solved || !torque.allFinite() || !(bound <= limits.torque_share * limit)) {
      std::snprintf(why, size, "the move needs %.2f N*m, beyond %.0f %% of the %.0f N*m limit",
                    bound, 100.0 * limits.torque_share, limit);
      *fail_time = t;
      return FiveBarMoveFault::kTorque;
    }
    if (need > peak) {
      peak = need;
      motor = std::abs(torque[0]) >= std::abs(torque[1]) ? 0 : 1;
    }
  }
  if (peak_torque) *peak_torque = peak;
  if (peak_motor) *peak_motor = motor;
  return FiveBarMoveFault::kNone;
}

FiveBarMoveFault checkFiveBarExcitation(const control::FiveBarController& controller,
                                        const FiveBarExcitation& excitation, int mode,
                                        const FiveBarCheckLimits& limits, double max_motor_speed,
                                        char* why, std::size_t size, double* fail_time) {
  const five_bar::FiveBarKinematics& k = controller.kinematics();
  *fail_time = 0.0;
  if (!excitation.start.allFinite()) {
    std::snprintf(why, size, "the start has a NaN or infinite coordinate");
    return FiveBarMoveFault::kPose;
  }
  if (const char* problem =
          seriesProblem(excitation.a, excitation.b, excitation.period, excitation.periods)) {
    std::snprintf(why, size, "%s", problem);
    return FiveBarMoveFault::kPose;
  }
  const double min_delta = fiveBarMinDelta(k, excitation.start, limits.zone);
  const double limit = controller.settings().torque_limit;
  const int samples = std::max(limits.samples, 64 * excitation.harmonics());
  for (int n = 0; n <= samples; ++n) {
    const double t = excitation.period * n / samples;
    *fail_time = t;
    const control::FiveBarDesired d = excitation.at(t);
    if (!fiveBarPoseAllowed(k, d.position, min_delta, mode, limits.type1_margin, why, size))
      return FiveBarMoveFault::kPose;
    Joints q;
    if (!k.inverse(d.position, q)) {
      std::snprintf(why, size, "(%.4f, %.4f) m is out of reach", d.position.x(), d.position.y());
      return FiveBarMoveFault::kPose;
    }
    const Joints speed = k.jacobians(d.position, q).j_inv * d.velocity;
    if (!(speed.cwiseAbs().maxCoeff() <= max_motor_speed)) {
      std::snprintf(why, size, "motor %d needs %.1f rad/s, beyond %.1f rad/s",
                    std::abs(speed[0]) >= std::abs(speed[1]) ? 1 : 2, speed.cwiseAbs().maxCoeff(),
                    max_motor_speed);
      return FiveBarMoveFault::kSpeed;
    }
    Joints torque = Joints::Zero();
    const bool solved = controller.inverseDynamics(d, torque);
    const double bound = kBetweenSamplesAllowance * torque.cwiseAbs().maxCoeff();
    if (!solved || !torque.allFinite() || !(bound <= limits.torque_share * limit)) {
      std::snprintf(why, size,
                    "the excitation needs %.2f N*m, beyond %.0f %% of the %.0f N*m limit", bound,
                    100.0 * limits.torque_share, limit);
      return FiveBarMoveFault::kTorque;
    }
  }
  return FiveBarMoveFault::kNone;
}

}  // namespace nacelle::trajectory
