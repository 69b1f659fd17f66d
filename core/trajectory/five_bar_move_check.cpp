// SPDX-License-Identifier: GPL-3.0-or-later
#include "trajectory/five_bar_move_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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
  FiveBarMoveChecker checker;
  checker.start(controller, move, mode, limits);
  checker.advance(std::numeric_limits<int>::max());
  const FiveBarMoveChecker::Verdict& v = checker.verdict();
  std::snprintf(why, size, "%s", v.why);
  *fail_time = v.fail_time;
  if (v.ok() && peak_torque) *peak_torque = v.peak_torque;
  if (v.ok() && peak_motor) *peak_motor = v.peak_motor;
  return v.fault;
}

FiveBarMoveFault checkFiveBarExcitation(const control::FiveBarController& controller,
                                        const FiveBarExcitation& excitation, int mode,
                                        const FiveBarCheckLimits& limits, double max_motor_speed,
                                        char* why, std::size_t size, double* fail_time) {
  FiveBarMoveChecker checker;
  checker.start(controller, excitation, mode, limits, max_motor_speed);
  checker.advance(std::numeric_limits<int>::max());
  std::snprintf(why, size, "%s", checker.verdict().why);
  *fail_time = checker.verdict().fail_time;
  return checker.verdict().fault;
}

namespace {

Point point(const planar::Pose& p) {
  return {p.x(), p.y()};
}

}  // namespace

void FiveBarMoveChecker::start(const control::FiveBarController& controller,
                               const CartesianMove& move, int mode,
                               const FiveBarCheckLimits& limits) {
  controller_ = &controller;
  move_ = move;
  limits_ = limits;
  mode_ = mode;
  verdict_ = Verdict{};
  next_ = 0;
  samples_ = std::max(1, limits.samples);
  min_delta_ = fiveBarMinDelta(controller.kinematics(), point(move.from()), limits.zone);
  stage_ = Stage::kPoses;
}

void FiveBarMoveChecker::start(const control::FiveBarController& controller,
                               const FiveBarExcitation& excitation, int mode,
                               const FiveBarCheckLimits& limits, double max_motor_speed) {
  controller_ = &controller;
  excitation_ = excitation;
  limits_ = limits;
  mode_ = mode;
  max_motor_speed_ = max_motor_speed;
  verdict_ = Verdict{};
  next_ = 0;
  stage_ = Stage::kExcitation;
  if (!excitation.start.allFinite()) {
    std::snprintf(verdict_.why, sizeof verdict_.why, "the start has a NaN or infinite coordinate");
    return finish(FiveBarMoveFault::kPose, 0.0);
  }
  if (const char* problem =
          seriesProblem(excitation.a, excitation.b, excitation.period, excitation.periods)) {
    std::snprintf(verdict_.why, sizeof verdict_.why, "%s", problem);
    return finish(FiveBarMoveFault::kPose, 0.0);
  }
  min_delta_ = fiveBarMinDelta(controller.kinematics(), excitation.start, limits.zone);
  samples_ = std::max(limits.samples, 64 * excitation.harmonics());
}

void FiveBarMoveChecker::finish(FiveBarMoveFault fault, double t) {
  verdict_.fault = fault;
  verdict_.fail_time = t;
  stage_ = Stage::kDone;
}

bool FiveBarMoveChecker::advance(int samples) {
  for (int n = 0; n < samples && stage_ != Stage::kDone; ++n) {
    switch (stage_) {
      case Stage::kPoses:
        // Where it goes first, then what it asks of the motors: a target out of reach is
        // reported as such, not as the torque of the stretched legs on the way there.
        if (!checkPose(next_++)) break;
        if (next_ > samples_) {
          // A sine-ramp whose t_a underflows to nothing jumps to its cruise speed: no instant
          // shows the acceleration, which no motor could give.
          if (!(move_.profile().peakAccelerationInstants()[0] > 0.0)) {
            std::snprintf(verdict_.why, sizeof verdict_.why,
                          "the acceleration phase is too short to have a single instant");
            finish(FiveBarMoveFault::kTorque, 0.0);
            break;
          }
          instants_ = CheckInstants(move_.profile(), limits_.samples);
          stage_ = Stage::kTorques;
        }
        break;
      case Stage::kTorques: {
        double t = 0.0;
        if (!instants_.next(t)) {
          finish(FiveBarMoveFault::kNone, 0.0);
          break;
        }
        checkTorque(t);
        break;
      }
      case Stage::kExcitation:
        if (checkExcitation(next_++) && next_ > samples_) finish(FiveBarMoveFault::kNone, 0.0);
        break;
      case Stage::kDone:
        break;
    }
  }
  return done();
}

bool FiveBarMoveChecker::checkPose(int n) {
  // Poses on the even grid alone: a short phase changes what the move asks of the motors, not
  // where it goes (two grid samples are at most ṡ_max·T/N ≤ 2/N of the segment apart, whatever
  // the phases).
  const double t = move_.duration() * n / samples_;
  if (fiveBarPoseAllowed(controller_->kinematics(), point(move_.at(t).pose), min_delta_, mode_,
                         limits_.type1_margin, verdict_.why, sizeof verdict_.why))
    return true;
  finish(FiveBarMoveFault::kPose, t);
  return false;
}

bool FiveBarMoveChecker::checkTorque(double t) {
  const CartesianSetpoint s = move_.at(t);
  Joints torque = Joints::Zero();
  const bool solved = controller_->inverseDynamics(
      control::FiveBarDesired{point(s.pose), point(s.velocity), point(s.acceleration)}, torque);
  const double need = torque.cwiseAbs().maxCoeff();
  const double limit = controller_->settings().torque_limit;
  // Raised by what a peak can rise between two samples; not-within rather than beyond, and
  // finite, since an acceleration that overflowed makes NaNs, which are beyond no limit.
  const double bound = kBetweenSamplesAllowance * need;
  if (!solved || !torque.allFinite() || !(bound <= limits_.torque_share * limit)) {
    std::snprintf(verdict_.why, sizeof verdict_.why,
                  "the move needs %.2f N*m, beyond %.0f %% of the %.0f N*m limit", bound,
                  100.0 * limits_.torque_share, limit);
    finish(FiveBarMoveFault::kTorque, t);
    return false;
  }
  if (need > verdict_.peak_torque) {
    verdict_.peak_torque = need;
    verdict_.peak_motor = std::abs(torque[0]) >= std::abs(torque[1]) ? 0 : 1;
  }
  return true;
}

bool FiveBarMoveChecker::checkExcitation(int n) {
  const five_bar::FiveBarKinematics& k = controller_->kinematics();
  const double t = excitation_.period * n / samples_;
  const control::FiveBarDesired d = excitation_.at(t);
  char* why = verdict_.why;
  const std::size_t size = sizeof verdict_.why;
  if (!fiveBarPoseAllowed(k, d.position, min_delta_, mode_, limits_.type1_margin, why, size)) {
    finish(FiveBarMoveFault::kPose, t);
    return false;
  }
  Joints q;
  if (!k.inverse(d.position, q)) {
    std::snprintf(why, size, "(%.4f, %.4f) m is out of reach", d.position.x(), d.position.y());
    finish(FiveBarMoveFault::kPose, t);
    return false;
  }
  const Joints speed = k.jacobians(d.position, q).j_inv * d.velocity;
  if (!(speed.cwiseAbs().maxCoeff() <= max_motor_speed_)) {
    std::snprintf(why, size, "motor %d needs %.1f rad/s, beyond %.1f rad/s",
                  std::abs(speed[0]) >= std::abs(speed[1]) ? 1 : 2, speed.cwiseAbs().maxCoeff(),
                  max_motor_speed_);
    finish(FiveBarMoveFault::kSpeed, t);
    return false;
  }
  Joints torque = Joints::Zero();
  const bool solved = controller_->inverseDynamics(d, torque);
  const double bound = kBetweenSamplesAllowance * torque.cwiseAbs().maxCoeff();
  const double limit = controller_->settings().torque_limit;
  if (!solved || !torque.allFinite() || !(bound <= limits_.torque_share * limit)) {
    std::snprintf(why, size, "the excitation needs %.2f N*m, beyond %.0f %% of the %.0f N*m limit",
                  bound, 100.0 * limits_.torque_share, limit);
    finish(FiveBarMoveFault::kTorque, t);
    return false;
  }
  return true;
}

}  // namespace nacelle::trajectory
