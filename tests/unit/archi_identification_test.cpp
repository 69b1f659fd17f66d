// SPDX-License-Identifier: GPL-3.0-or-later
// ARCHI's identification on synthetic runs from the model: several truths recovered through
// encoders with counts and noisy forces holding an internal force; what a poor run cannot see;
// recordings refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "identification/archi_identification.hpp"
#include "identification/zero_phase_derivatives.hpp"
#include "robots/friction.hpp"

namespace nacelle::identification {
namespace {

const archi::ArchiModel& nominal() {
  static const archi::ArchiModel m = config::loadArchiModel(config::defaultRobotConfig("archi"));
  return m;
}

constexpr double kPeriod = 5e-4;

/// A smooth rest-to-rest motion about (1.15, −0.55, 0.3): a sum of sines per coordinate under
/// a sin² window (zero speed and acceleration at both ends). `scale` per coordinate.
struct Motion {
  archi::Pose centre{1.15, -0.55, 0.3};
  archi::Pose scale{0.12, 0.07, 0.45};
  double duration = 8.0;
  void at(double t, archi::Pose& x, archi::Pose& v, archi::Pose& a) const {
    // Window w = sin²(πt/T) and its derivatives.
    const double k = std::numbers::pi / duration;
    const double w = std::pow(std::sin(k * t), 2), dw = k * std::sin(2 * k * t),
                 ddw = 2 * k * k * std::cos(2 * k * t);
    const double freq[3][2] = {{0.7, 1.9}, {1.1, 2.3}, {0.9, 1.6}};
    for (int c = 0; c < 3; ++c) {
      double s = 0, ds = 0, dds = 0;
      for (int h = 0; h < 2; ++h) {
        const double o = 2 * std::numbers::pi * freq[c][h];
        s += std::sin(o * t + c);
        ds += o * std::cos(o * t + c);
        dds += -o * o * std::sin(o * t + c);
      }
      x[c] = centre[c] + scale[c] * w * s;
      v[c] = scale[c] * (dw * s + w * ds);
      a[c] = scale[c] * (ddw * s + 2 * dw * ds + w * dds);
    }
  }
};

/// A run of `motion` on a robot with parameters `truth`: encoders with 1 µm counts, forces
/// with 0.5 N of noise and an internal force no motion shows.
ArchiRecording synthetic(const ArchiDynamicParameters& truth, const Motion& motion, unsigned seed) {
  const archi::ArchiDynamics dynamics(nominal());
  const archi::ArchiKinematics& kinematics = dynamics.kinematics();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  ArchiRecording r;
  r.period = kPeriod;
  const int n = static_cast<int>(motion.duration / kPeriod);
  for (int k = 0; k <= n; ++k) {
    const double t = k * kPeriod;
    archi::Pose x, v, a;
    motion.at(t, x, v, a);
    archi::DriveVector q;
    archi::DriveJacobian jm;
    EXPECT_TRUE(kinematics.inverse(x, q, jm));
    // The model's equations written out apart from the regressor.
    const archi::DriveVector q_dot = jm * v, q_ddot = dynamics.driveAcceleration(x, v, a);
    archi::DriveVector drive_side;
    for (int i = 0; i < 4; ++i)
      drive_side[i] = truth.drive_mass[i] * q_ddot[i] + truth.viscous_friction[i] * q_dot[i] +
                      truth.coulomb_friction[i] * friction::smoothSign(q_dot[i]);
    const Eigen::Vector3d wrench =
        Eigen::Vector3d(truth.translating_mass * a.x(), truth.translating_mass * a.y(),
                        truth.rotating_inertia * a.z()) +
        jm.transpose() * drive_side;
    // The least forces that give it, plus an internal force along Jᵀ's null vector (by
    // cofactors: the i-th is ± the determinant of Jᵀ without column i).
    const Eigen::Matrix<double, 3, 4> jt = jm.transpose();
    archi::DriveVector internal;
    for (int i = 0; i < 4; ++i) {
      Eigen::Matrix3d minor;
      for (int c = 0, m = 0; c < 4; ++c)
        if (c != i) minor.col(m++) = jt.col(c);
      internal[i] = (i % 2 == 0 ? 1.0 : -1.0) * minor.determinant();
    }
    internal.normalize();
    archi::DriveVector force =
        jm * (jt * jm).ldlt().solve(wrench) + (40.0 + 30.0 * std::sin(3.0 * t)) * internal;
    for (int i = 0; i < 4; ++i) {
      force[i] += 0.5 * noise(rng);
      q[i] = 1e-6 * std::round(q[i] / 1e-6);
    }
    r.time.push_back(t);
    r.position.push_back(q);
    r.force.push_back(force);
  }
  return r;
}

ArchiDynamicParameters truthNumber(int which) {
  ArchiDynamicParameters t = lumpedParameters(nominal());
  const archi::DriveVector masses[3] = {
      {3.3, 3.3, 3.3, 3.3}, {3.0, 3.6, 3.2, 3.9}, {4.2, 3.1, 3.5, 2.8}};
  const archi::DriveVector viscous[3] = {{8, 8, 8, 8}, {5, 12, 9, 7}, {14, 6, 10, 4}};
  const archi::DriveVector coulomb[3] = {{6, 6, 6, 6}, {4, 9, 6, 7.5}, {8, 3, 5, 10}};
  t.translating_mass *= 1.0 + 0.1 * which;
  t.rotating_inertia *= 1.0 + 0.5 * which;
  t.drive_mass = masses[which];
  t.viscous_friction = viscous[which];
  t.coulomb_friction = coulomb[which];
  return t;
}

TEST(ArchiIdentification, RecoversThreeDifferentTruths) {
  for (int which = 0; which < 3; ++which) {
    const ArchiDynamicParameters truth = truthNumber(which);
    const ArchiIdentification id =
        identifyArchi(nominal(), synthetic(truth, Motion{}, 7u + static_cast<unsigned>(which)));
    ASSERT_EQ(id.outcome, ArchiIdentificationOutcome::kIdentified) << id.problem;
    const ArchiParameterVector expected = truth.vector(), got = id.identified.vector();
    for (int p = 0; p < kArchiParameterCount; ++p) {
      // Masses to 1 %, friction (tens of newtons against hundreds) to 5 %.
      const double tolerance = p < kViscousFriction ? 0.01 : 0.05;
      EXPECT_NEAR(got[p], expected[p], tolerance * expected[p])
          << "truth " << which << ", " << parameterName(p);
      EXPECT_LT(id.solution.sigma_percent[p], 10.0)
          << "truth " << which << ", " << parameterName(p);
    }
    EXPECT_LT(id.solution.condition_number, 1e3);
  }
}

TEST(ArchiIdentification, APureTranslationCannotSeeTheInertiaNorTellTheDrivesApart) {
  Motion along_x;
  along_x.scale = {0.15, 0.0, 0.0};
  const ArchiIdentification id = identifyArchi(nominal(), synthetic(truthNumber(1), along_x, 3u));
  EXPECT_EQ(id.outcome, ArchiIdentificationOutcome::kPartial);
  EXPECT_FALSE(id.solution.base[kRotatingInertia]) << "θ never accelerates";
  // The nacelle's and the four drives' masses all move as one: at most three combinations show
  // in three equations whose Jacobian does not change.
  int masses_seen = id.solution.base[kTranslatingMass] ? 1 : 0;
  for (int i = 0; i < 4; ++i) masses_seen += id.solution.base[kDriveMass + i] ? 1 : 0;
  EXPECT_LE(masses_seen, 3);
  EXPECT_LT(id.solution.rank, kArchiParameterCount);
  // What is not seen keeps the nominal value.
  EXPECT_EQ(id.identified.rotating_inertia, lumpedParameters(nominal()).rotating_inertia);
}

TEST(ArchiIdentification, RefusesGapsFaultsAndShortRuns) {
  const ArchiRecording good = synthetic(truthNumber(0), Motion{}, 1u);
  ArchiRecording gap = good;
  gap.time.erase(gap.time.begin() + 5000);
  gap.position.erase(gap.position.begin() + 5000);
  gap.force.erase(gap.force.begin() + 5000);
  ArchiIdentification id = identifyArchi(nominal(), gap);
  EXPECT_EQ(id.outcome, ArchiIdentificationOutcome::kBadRecording);
  EXPECT_NE(id.problem.find("gap between samples 4999 and 5000"), std::string::npos) << id.problem;

  ArchiRecording fault = good;
  fault.force[700][2] = std::numeric_limits<double>::quiet_NaN();
  id = identifyArchi(nominal(), fault);
  EXPECT_EQ(id.outcome, ArchiIdentificationOutcome::kBadRecording);
  EXPECT_NE(id.problem.find("sample 700"), std::string::npos) << id.problem;

  ArchiRecording short_run = good;
  short_run.time.resize(1000);
  short_run.position.resize(1000);
  short_run.force.resize(1000);
  EXPECT_EQ(identifyArchi(nominal(), short_run).outcome, ArchiIdentificationOutcome::kBadRecording);
}

TEST(ZeroPhaseDerivatives, ASineKeepsItsPhaseAndItsDerivatives) {
  // 2 Hz through a 30 Hz low-pass at 2 kHz: no lag, and derivatives to 0.1 %.
  const int n = 8000;
  Eigen::MatrixXd x(n, 1);
  const double o = 2 * std::numbers::pi * 2.0;
  for (int k = 0; k < n; ++k) x(k, 0) = std::sin(o * k * kPeriod);
  const Eigen::MatrixXd smooth = zeroPhaseLowPass(x, 30.0, 1.0 / kPeriod);
  Eigen::MatrixXd v, a;
  centralDifferences(smooth, kPeriod, v, a);
  double worst = 0, worst_v = 0, worst_a = 0;
  for (int k = 1000; k < n - 1000; ++k) {
    const double t = k * kPeriod;
    worst = std::max(worst, std::abs(smooth(k, 0) - std::sin(o * t)));
    worst_v = std::max(worst_v, std::abs(v(k, 0) - o * std::cos(o * t)) / o);
    worst_a = std::max(worst_a, std::abs(a(k, 0) + o * o * std::sin(o * t)) / (o * o));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst_v, 1e-3);
  EXPECT_LT(worst_a, 1e-3);
}

}  // namespace
}  // namespace nacelle::identification
