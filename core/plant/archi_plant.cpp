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

ArchiPlantTruth plantTruth(const archi::ArchiModel& nominal, const ArchiPlantSettings& settings) {
  const archi::ArchiModel m = trueModel(nominal, settings.mismatch);
  const ArchiPlantValues& v = settings.values;
  const DriveVector all = DriveVector::Ones();
  ArchiPlantTruth t;
  t.nacelle_mass = v.nacelle_mass.value_or(m.nacelle_mass) * settings.mass_scale;
  t.nacelle_inertia =
      v.nacelle_inertia.value_or(m.nacelle_inertia) * settings.mass_scale * settings.inertia_scale;
  t.arm_mass = v.arm_mass.value_or(m.arm_mass) * settings.mass_scale;
  t.carriage_mass = v.carriage_mass.value_or(m.carriage_mass * all) * settings.mass_scale;
  t.viscous_friction =
      v.viscous_friction.value_or(m.viscous_friction * all) * settings.friction_scale;
  t.coulomb_friction =
      v.coulomb_friction.value_or(m.coulomb_friction * all) * settings.friction_scale;
  t.force_gain = v.force_gain.value_or(all);
  return t;
}

namespace {
/// The true geometry and limits with the truth's masses and frictions, the drives' as their
/// mean (exactly their value where they are equal: ArchiDynamics then is the whole dynamics).
archi::ArchiModel truthModel(archi::ArchiModel m, const ArchiPlantTruth& t) {
  const auto common = [](const DriveVector& v) {
    return (v.array() == v[0]).all() ? v[0] : v.mean();
  };
  m.nacelle_mass = t.nacelle_mass;
  m.nacelle_inertia = t.nacelle_inertia;
  m.arm_mass = t.arm_mass;
  m.carriage_mass = common(t.carriage_mass);
  m.viscous_friction = common(t.viscous_friction);
  m.coulomb_friction = common(t.coulomb_friction);
  return m;
}
}  // namespace

ArchiPlant::ArchiPlant(const archi::ArchiModel& nominal, const ArchiPlantSettings& settings,
                       double period)
    : truth_(plantTruth(nominal, settings)),
      model_(truthModel(nominal, truth_)),
      dynamics_(model_),
      equal_drive_masses_((truth_.carriage_mass.array() == truth_.carriage_mass[0]).all()),
      drive_mass_(truth_.carriage_mass + 0.5 * truth_.arm_mass * DriveVector::Ones()),
      settings_(settings),
      period_(period),
      rate_(1.0 / period),
      counts_per_metre_(settings.position_resolution > 0.0 ? 1.0 / settings.position_resolution
                                                           : 0.0),
      force_time_constant_(1.0 / (2.0 * std::numbers::pi * settings.force_bandwidth)),
      noise_rng_(settings.noise_seed) {
  const double d = model_.nacelle_half_width;
  const double translating = truth_.nacelle_mass + 2.0 * truth_.arm_mass;
  nacelle_mass_ = {translating, translating,
                   truth_.nacelle_inertia + 2.0 * truth_.arm_mass * d * d};
  for (int i = 0; i < 4; ++i) {
    const archi::DriveLimits& limits = model_.drives[static_cast<std::size_t>(i)];
    stroke_min_[i] = limits.stroke_min;
    stroke_max_[i] = limits.stroke_max;
    max_speed_[i] = limits.max_speed;
    max_force_[i] = limits.max_force;
  }
  assert(settings.substeps >= 1 && 2 * settings.substeps < static_cast<int>(decay_.size()));
  const double half_step = period / settings.substeps / 2.0;
  for (std::size_t k = 0; k < decay_.size(); ++k)
    decay_[k] = std::exp(-static_cast<double>(k) * half_step / force_time_constant_);
}

void ArchiPlant::invert(const archi::MotionTerms& t, PerDriveMassInverse& inverse) const {
  // M = M_x + J_mᵀ diag(m) J_m, J_m's first column all ones; its inverse by cofactors (M is
  // symmetric positive definite: M_x is).
  const auto jy = t.jm.col(1), jt = t.jm.col(2);
  const DriveVector mjy = drive_mass_.cwiseProduct(jy), mjt = drive_mass_.cwiseProduct(jt);
  const double mxx = nacelle_mass_.x() + drive_mass_.sum();
  const double mxy = mjy.sum(), mxt = mjt.sum();
  const double myy = nacelle_mass_.y() + mjy.dot(jy), myt = mjy.dot(jt);
  const double mtt = nacelle_mass_.z() + mjt.dot(jt);
  const double c_xx = myy * mtt - myt * myt, c_xy = mxt * myt - mxy * mtt,
               c_xt = mxy * myt - mxt * myy;
  const double inv_det = 1.0 / (mxx * c_xx + mxy * c_xy + mxt * c_xt);
  inverse = {c_xx * inv_det,
             c_xy * inv_det,
             c_xt * inv_det,
             (mxx * mtt - mxt * mxt) * inv_det,
             (mxy * mxt - mxx * myt) * inv_det,
             (mxx * myy - mxy * mxy) * inv_det};
}

Pose ArchiPlant::accelerate(const archi::MotionTerms& t, const PerDriveMassInverse& inverse,
                            const DriveVector& force) const {
  const DriveVector v = force - drive_mass_.cwiseProduct(t.bias);
  return inverse * archi::Wrench(v.sum(), t.jm.col(1).dot(v), t.jm.col(2).dot(v));
}

double ArchiPlant::kineticEnergy() const {
  const DriveVector q_dot = dynamics_.kinematics().jacobian(pose_) * velocity_;
  return 0.5 * (velocity_.dot(nacelle_mass_.cwiseProduct(velocity_)) +
                q_dot.dot(drive_mass_.cwiseProduct(q_dot)));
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
  invert(terms_, mass_inverse_);
  invert(terms_, per_drive_inverse_);
  terms_fresh_ = true;
  noise_rng_.seed(settings_.noise_seed);
  measure();
  previous_reading_ = feedback_.position;
  feedback_.velocity.setZero();
  return true;
}

template <class MassInverse>
ArchiPlant::State ArchiPlant::derivative(const State& s, units::CosSin trig,
                                         const DriveVector& force, Pose& acceleration,
                                         archi::MotionTerms& terms,
                                         MassInverse& mass_inverse) const {
  if (!dynamics_.motionTerms(s.pose, s.velocity, trig.cos, trig.sin, terms)) {
    State ds{};
    ds.pose.setConstant(std::numeric_limits<double>::quiet_NaN());
    ds.velocity.setConstant(std::numeric_limits<double>::quiet_NaN());
    return ds;
  }
  invert(terms, mass_inverse);
  return rates(s, terms, mass_inverse, force, acceleration);
}

template <class MassInverse>
ArchiPlant::State ArchiPlant::rates(const State& s, const archi::MotionTerms& terms,
                                    const MassInverse& mass_inverse, const DriveVector& force,
                                    Pose& acceleration) const {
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
    resisting = truth_.viscous_friction.cwiseProduct(q_dot) +
                truth_.coulomb_friction.cwiseProduct(friction::smoothSign(q_dot));
  }
  for (int i = 0; !within_limits && i < 4; ++i) {
    const archi::DriveLimits& limits = model_.drives[static_cast<std::size_t>(i)];
    double f = force[i];
    const double excess = std::abs(q_dot[i]) - limits.max_speed;
    if (excess > 0.0 && f * q_dot[i] > 0.0)
      f *= std::clamp(1.0 - excess / kSpeedLimiterBand, 0.0, 1.0);
    applied[i] = f;
    double r = truth_.viscous_friction[i] * q_dot[i] +
               truth_.coulomb_friction[i] * friction::smoothSign(q_dot[i]);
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
  acceleration = accelerate(terms, mass_inverse, applied - resisting);
  return State{s.velocity, acceleration, applied.dot(q_dot), resisting.dot(q_dot)};
}

bool ArchiPlant::step(const DriveVector& force_command) {
  if (!healthy_) return false;
  // ArchiDynamics's block form where the masses are equal: 244 ns a step against 283 ns
  // (tests/bench, plant/step and plant/step-unequal-drives).
  return equal_drive_masses_ ? advance(force_command, mass_inverse_)
                             : advance(force_command, per_drive_inverse_);
}

template <class MassInverse>
bool ArchiPlant::advance(const DriveVector& force_command, MassInverse& current_inverse) {
  // The amplifier's force loop tracks its saturated command with a first-order lag; what
  // reaches the carriage is its output times the drive's force gain.
  DriveVector target;
  for (int i = 0; i < 4; ++i)
    target[i] = truth_.force_gain[i] * std::clamp(force_command[i], -max_force_[i], max_force_[i]);
  if (!target.allFinite()) target.setZero();  // an amplifier ignores a garbage command

  const double h = period_ / settings_.substeps;
  const auto add = [](const State& s, const State& d, double k) {
    return State{s.pose + k * d.pose, s.velocity + k * d.velocity,
                 s.amplifier_work + k * d.amplifier_work, s.dissipated + k * d.dissipated};
  };
  State s{pose_, velocity_, amplifier_work_, dissipated_};
  Pose acceleration;
  archi::MotionTerms terms;
  MassInverse mass_inverse;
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
                         ? rates(s, terms_, current_inverse, f_start, acceleration)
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
  current_inverse = mass_inverse;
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
