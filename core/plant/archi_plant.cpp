// SPDX-License-Identifier: GPL-3.0-or-later
#include "plant/archi_plant.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "robots/friction.hpp"

namespace nacelle::plant {
namespace {

/// Above its speed limit an amplifier fades the force that would speed the drive up further,
/// to nothing 5 cm/s beyond it.
constexpr double kSpeedLimiterBand = 0.05;

/// std::round, which x86-64's baseline has no instruction for (a libm call each, four a
/// cycle), by truncation: the same result for every x.
double roundToCount(double x) {
  if (!(std::abs(x) < 0x1p52)) return std::round(x);
  const double t = static_cast<double>(static_cast<std::int64_t>(x));
  const double frac = x - t;  // exact: t and x share their integer part
  if (frac >= 0.5) return t + 1.0;
  if (frac <= -0.5) return t - 1.0;
  return std::copysign(t, x);  // std::round(−0.3) is −0
}

}  // namespace

archi::ArchiModel trueModel(const archi::ArchiModel& nominal, double mismatch) {
  archi::ArchiModel m = nominal;
  const double scale = 1.0 + mismatch;
  m.carriage_mass *= scale;
  m.nacelle_mass *= scale;
  m.nacelle_inertia *= scale;
  m.arm_mass *= scale;
  m.viscous_friction *= scale;
  m.coulomb_friction *= scale;
  return m;
}

namespace {
archi::ArchiModel scaledModel(archi::ArchiModel m, const ArchiPlantSettings& settings) {
  m.carriage_mass *= settings.mass_scale;
  m.nacelle_mass *= settings.mass_scale;
  m.nacelle_inertia *= settings.mass_scale * settings.inertia_scale;
  m.arm_mass *= settings.mass_scale;
  m.viscous_friction *= settings.friction_scale;
  m.coulomb_friction *= settings.friction_scale;
  return m;
}
}  // namespace

ArchiPlant::ArchiPlant(const archi::ArchiModel& nominal, const ArchiPlantSettings& settings,
                       double period)
    : model_(scaledModel(trueModel(nominal, settings.mismatch), settings)),
      dynamics_(model_),
      settings_(settings),
      period_(period),
      rate_(1.0 / period),
      counts_per_metre_(settings.position_resolution > 0.0 ? 1.0 / settings.position_resolution
                                                           : 0.0),
      force_time_constant_(1.0 / (2.0 * std::numbers::pi * settings.force_bandwidth)),
      noise_rng_(settings.noise_seed) {
  for (int i = 0; i < 4; ++i) {
    const archi::DriveLimits& limits = model_.drives[static_cast<std::size_t>(i)];
    stroke_min_[i] = limits.stroke_min;
    stroke_max_[i] = limits.stroke_max;
    max_speed_[i] = limits.max_speed;
  }
  assert(settings.substeps >= 1 && 2 * settings.substeps < static_cast<int>(decay_.size()));
  const double half_step = period / settings.substeps / 2.0;
  for (std::size_t k = 0; k < decay_.size(); ++k)
    decay_[k] = std::exp(-static_cast<double>(k) * half_step / force_time_constant_);
}

bool ArchiPlant::reset(const Pose& pose) {
  pose_ = pose;
  velocity_.setZero();
  acceleration_.setZero();
  force_.setZero();
  amplifier_work_ = dissipated_ = time_ = 0.0;
  trig_ = {std::cos(pose_.z()), std::sin(pose_.z())};
  trig_steps_ = 0;
  healthy_ =
      pose.allFinite() && dynamics_.motionTerms(pose_, velocity_, trig_.cos, trig_.sin, terms_);
  for (int i = 0; healthy_ && i < 4; ++i) {
    const archi::DriveLimits& limits = model_.drives[static_cast<std::size_t>(i)];
    healthy_ = terms_.q[i] >= limits.stroke_min && terms_.q[i] <= limits.stroke_max;
  }
  if (!healthy_) return false;
  mass_inverse_ = dynamics_.massInverse(terms_);
  terms_fresh_ = true;
  noise_rng_.seed(settings_.noise_seed);
  measure();
  previous_reading_ = feedback_.position;
  feedback_.velocity.setZero();
  return true;
}

ArchiPlant::State ArchiPlant::derivative(const State& s, units::CosSin trig,
                                         const DriveVector& force, Pose& acceleration,
                                         archi::MotionTerms& terms,
                                         archi::TaskMassInverse& mass_inverse) const {
  if (!dynamics_.motionTerms(s.pose, s.velocity, trig.cos, trig.sin, terms)) {
    State ds{};
    ds.pose.setConstant(std::numeric_limits<double>::quiet_NaN());
    ds.velocity.setConstant(std::numeric_limits<double>::quiet_NaN());
    return ds;
  }
  mass_inverse = dynamics_.massInverse(terms);
  return rates(s, terms, mass_inverse, force, acceleration);
}

ArchiPlant::State ArchiPlant::rates(const State& s, const archi::MotionTerms& terms,
                                    const archi::TaskMassInverse& mass_inverse,
                                    const DriveVector& force, Pose& acceleration) const {
  const DriveVector& q = terms.q;
  const DriveVector& q_dot = terms.drive_velocity;

  DriveVector applied, resisting;
  // Almost always every drive is inside its stroke and under its speed limit: then the
  // amplifiers' forces pass unchanged and only friction resists, four drives at once.
  const bool within_limits = (q_dot.cwiseAbs() - max_speed_).maxCoeff() <= 0.0 &&
                             (stroke_min_ - q).maxCoeff() <= 0.0 &&
                             (q - stroke_max_).maxCoeff() <= 0.0;
  if (within_limits) {
    applied = force;
    resisting =
        model_.viscous_friction * q_dot + model_.coulomb_friction * friction::smoothSign(q_dot);
  }
  for (int i = 0; !within_limits && i < 4; ++i) {
    const archi::DriveLimits& limits = model_.drives[static_cast<std::size_t>(i)];
    double f = force[i];
    const double excess = std::abs(q_dot[i]) - limits.max_speed;
    if (excess > 0.0 && f * q_dot[i] > 0.0)
      f *= std::clamp(1.0 - excess / kSpeedLimiterBand, 0.0, 1.0);
    applied[i] = f;
    double r = model_.viscous_friction * q_dot[i] +
               model_.coulomb_friction * friction::smoothSign(q_dot[i]);
    // End stops: a stiff spring-damper, acting only while the carriage is past its stroke.
    const double below = limits.stroke_min - q[i];
    const double above = q[i] - limits.stroke_max;
    if (below > 0.0)
      r -= settings_.end_stop_stiffness * below +
           settings_.end_stop_damping * std::max(0.0, -q_dot[i]);
    if (above > 0.0)
      r += settings_.end_stop_stiffness * above +
           settings_.end_stop_damping * std::max(0.0, q_dot[i]);
    resisting[i] = r;
  }
  acceleration = dynamics_.acceleration(terms, mass_inverse, applied - resisting);
  return State{s.velocity, acceleration, applied.dot(q_dot), resisting.dot(q_dot)};
}

bool ArchiPlant::step(const DriveVector& force_command) {
  if (!healthy_) return false;
  // The amplifier's force loop tracks its saturated command with a first-order lag.
  DriveVector target;
  for (int i = 0; i < 4; ++i) {
    const double max_force = model_.drives[static_cast<std::size_t>(i)].max_force;
    target[i] = std::clamp(force_command[i], -max_force, max_force);
  }
  if (!target.allFinite()) target.setZero();  // an amplifier ignores a garbage command

  const double h = period_ / settings_.substeps;
  const auto add = [](const State& s, const State& d, double k) {
    return State{s.pose + k * d.pose, s.velocity + k * d.velocity,
                 s.amplifier_work + k * d.amplifier_work, s.dissipated + k * d.dissipated};
  };
  State s{pose_, velocity_, amplifier_work_, dissipated_};
  Pose acceleration;
  archi::MotionTerms terms;
  archi::TaskMassInverse mass_inverse;
  units::CosSin trig = trig_;  // of s
  for (int n = 0; n < settings_.substeps; ++n) {
    const DriveVector f_start = forceAt(force_, target, 2 * n);
    const DriveVector f_mid = forceAt(force_, target, 2 * n + 1);
    const DriveVector f_end = forceAt(force_, target, 2 * n + 2);
    if (n > 0) trig = {std::cos(s.pose.z()), std::sin(s.pose.z())};
    // A stage's θ is a step of k·θ̇ from s's, whose trigonometry is known.
    const auto stage = [&](const State& k, double dt) {
      return units::cosSinAfterStep(s.pose.z(), trig.cos, trig.sin, dt * k.pose.z());
    };
    // The first stage is at the state the last step ended in, whose terms it kept.
    const State k1 = n == 0 && terms_fresh_
                         ? rates(s, terms_, mass_inverse_, f_start, acceleration)
                         : derivative(s, trig, f_start, acceleration, terms, mass_inverse);
    const State k2 =
        derivative(add(s, k1, h / 2), stage(k1, h / 2), f_mid, acceleration, terms, mass_inverse);
    const State k3 =
        derivative(add(s, k2, h / 2), stage(k2, h / 2), f_mid, acceleration, terms, mass_inverse);
    const State k4 =
        derivative(add(s, k3, h), stage(k3, h), f_end, acceleration, terms, mass_inverse);
    State next = s;
    next.pose += h / 6 * (k1.pose + 2 * k2.pose + 2 * k3.pose + k4.pose);
    next.velocity += h / 6 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
    next.amplifier_work +=
        h / 6 *
        (k1.amplifier_work + 2 * k2.amplifier_work + 2 * k3.amplifier_work + k4.amplifier_work);
    next.dissipated +=
        h / 6 * (k1.dissipated + 2 * k2.dissipated + 2 * k3.dissipated + k4.dissipated);
    // An unreachable intermediate pose poisons the increments with NaN.
    if (!next.pose.allFinite() || !next.velocity.allFinite()) {
      healthy_ = false;
      return false;
    }
    s = next;
  }
  force_ = forceAt(force_, target, 2 * settings_.substeps);
  // The acceleration and drive motion at the new state, for the sensors and the record.
  // (An unreachable state leaves terms as they were: then not the state's.)
  // Its trigonometry stepped from the last state's, and from libm every kTrigRefresh-th step:
  // each series step is within a few ulp, so the error a chain of steps adds up stays below
  // 1e-13, where libm every step was a sixtieth of the plant's instructions.
  if (settings_.substeps == 1 && ++trig_steps_ < kTrigRefresh) {
    trig = units::cosSinAfterStep(pose_.z(), trig_.cos, trig_.sin, s.pose.z() - pose_.z());
  } else {
    trig = {std::cos(s.pose.z()), std::sin(s.pose.z())};
    trig_steps_ = 0;
  }
  const bool fresh =
      derivative(s, trig, force_, acceleration, terms, mass_inverse).pose.allFinite();
  if (!acceleration.allFinite()) {
    healthy_ = false;
    return false;
  }
  pose_ = s.pose;
  velocity_ = s.velocity;
  amplifier_work_ = s.amplifier_work;
  dissipated_ = s.dissipated;
  acceleration_ = acceleration;
  trig_ = trig;
  terms_ = terms;
  mass_inverse_ = mass_inverse;
  terms_fresh_ = fresh;
  time_ += period_;
  measure();
  return true;
}

void ArchiPlant::measure() {
  // The controller waits on these readings: products by reciprocals computed once, not
  // divisions (a count changes only where a reading lies within an ulp of half a count).
  DriveVector reading = trueDrivePositions() + settings_.drive_offsets;
  for (int i = 0; i < 4; ++i) {
    if (settings_.position_noise > 0.0) reading[i] += settings_.position_noise * noise_(noise_rng_);
    if (settings_.position_resolution > 0.0)
      reading[i] = settings_.position_resolution * roundToCount(reading[i] * counts_per_metre_);
  }
  feedback_.velocity = (reading - previous_reading_) * rate_;
  feedback_.position = reading;
  previous_reading_ = reading;
}

}  // namespace nacelle::plant
