// SPDX-License-Identifier: GPL-3.0-or-later
// Self-calibration of ARCHI's drive offsets from the fourth encoder: known truths recovered
// from synthetic readings (IK of the true geometry + offsets + encoder noise), the common
// offset unobservable and fixed by the gauge, degenerate and bad readings refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "calibration/archi_calibration_poses.hpp"
#include "calibration/archi_self_calibration.hpp"
#include "robots/archi/archi_kinematics.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "support/test_robot.hpp"

namespace nacelle::calibration {
namespace {

using archi::ArchiKinematics;
using archi::ArchiModel;
using testing::archiModel;

/// What the true robot's encoders read at `poses`: its geometry, its offsets, Gaussian noise
/// (m rms) and the plant's 1 µm count.
std::vector<DriveVector> readingsAt(const ArchiModel& truth, const std::vector<Pose>& poses,
                                    const DriveVector& offsets, double noise, unsigned seed) {
  const ArchiKinematics kinematics(truth);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<DriveVector> readings;
  for (const Pose& pose : poses) {
    DriveVector q;
    EXPECT_TRUE(kinematics.inverse(pose, q)) << pose.transpose();
    for (int i = 0; i < 4; ++i) {
      const double value = q[i] + offsets[i] + noise * gauss(rng);
      q[i] = 1e-6 * std::round(value * 1e6);
    }
    readings.push_back(q);
  }
  return readings;
}

DriveVector zeroMean(const DriveVector& offsets) {
  return (offsets.array() - offsets.mean()).matrix();
}

std::vector<Pose> designed(int count = 30, std::uint64_t seed = 1) {
  CalibrationPoseOptions options;
  options.count = count;
  options.seed = seed;
  return designCalibrationPoses(archiModel(), options).poses;
}

// Offsets of up to ±5 mm in different patterns (the "Done when"), 3 µm of encoder noise
// and the 1 µm count: recovered within 0.5 mm in the zero-mean gauge, within a few reported σ,
// and the closure's residual falls from millimetres to the noise.
TEST(ArchiSelfCalibration, RecoversOffsetPatternsWithinHalfMillimetre) {
  const std::vector<Pose> poses = designed();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> within(-5e-3, 5e-3);
  std::vector<DriveVector> truths = {
      {5e-3, -5e-3, 5e-3, -5e-3},  // alternating: each pair's spread
      {5e-3, 5e-3, -5e-3, -5e-3},  // the pairs apart: their relative shift
      {-5e-3, 0.0, 0.0, 5e-3},     // one drive each end
      {0.0, 0.0, 5e-3, 0.0},       // a single drive
      {5e-3, -4.5e-3, 0.5e-3, 4e-3},
  };
  for (int k = 0; k < 5; ++k)
    truths.emplace_back(within(rng), within(rng), within(rng), within(rng));
  unsigned seed = 1;
  for (const DriveVector& truth : truths) {
    SCOPED_TRACE(::testing::Message() << "truth (mm) " << 1e3 * truth.transpose());
    const std::vector<DriveVector> readings = readingsAt(archiModel(), poses, truth, 3e-6, seed++);
    const ArchiCalibrationResult r = calibrateArchi(archiModel(), readings);
    ASSERT_TRUE(r.ok()) << describe(r);
    const DriveVector error = r.offsets - zeroMean(truth);
    EXPECT_LT(error.lpNorm<Eigen::Infinity>(), 0.5e-3) << describe(r);
    // The σ the report gives are honest: the error lies within a few of them.
    for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(error[i]), 5.0 * r.offset_sigma[i] + 1e-6);
    EXPECT_NEAR(r.offsets.sum(), 0.0, 1e-12) << "the zero-mean gauge";
    // The solver did something: millimetres of closure before, the noise after.
    EXPECT_GT(r.rms_before, 100.0 * r.rms_after) << describe(r);
    EXPECT_LT(r.rms_after, 6e-6);
    EXPECT_GT(r.offsets.lpNorm<Eigen::Infinity>(), 1e-3);
    EXPECT_GE(r.iterations, 1);
    EXPECT_EQ(r.observable_rank, 3);
  }
}

// A robot whose arms and nacelle are not the nominal ones: L and d come out with the offsets.
// Not estimating them leaves the offsets wrong and says so through a residual far above the
// noise.
TEST(ArchiSelfCalibration, EstimatesArmLengthAndHalfWidthWhenAsked) {
  ArchiModel truth_model = archiModel();
  truth_model.arm_length += 1.5e-3;
  truth_model.nacelle_half_width -= 0.8e-3;
  const std::vector<Pose> poses = designed(40);
  const DriveVector truth(-3e-3, 4e-3, 5e-3, -2e-3);
  const std::vector<DriveVector> readings = readingsAt(truth_model, poses, truth, 3e-6, 11);

  ArchiCalibrationOptions options;
  options.estimate_arm_length = true;
  options.estimate_half_width = true;
  const ArchiCalibrationResult r = calibrateArchi(archiModel(), readings, options);
  ASSERT_TRUE(r.ok()) << describe(r);
  EXPECT_EQ(r.observable_rank, 5);
  EXPECT_LT((r.offsets - zeroMean(truth)).lpNorm<Eigen::Infinity>(), 0.5e-3) << describe(r);
  EXPECT_NEAR(r.arm_length, truth_model.arm_length, 0.1e-3) << describe(r);
  EXPECT_NEAR(r.half_width, truth_model.nacelle_half_width, 0.1e-3) << describe(r);
  EXPECT_GT(r.arm_length_sigma, 0.0);
  EXPECT_LT(r.rms_after, 6e-6);

  const ArchiCalibrationResult offsets_only = calibrateArchi(archiModel(), readings);
  ASSERT_TRUE(offsets_only.ok()) << describe(offsets_only);
  EXPECT_GT(offsets_only.rms_after, 10.0 * r.rms_after) << describe(offsets_only);
}

// The common offset is a translation of the nacelle along the rail: adding 3 mm to every drive
// changes nothing the readings can tell, and the report says so.
TEST(ArchiSelfCalibration, CommonOffsetIsUnobservableAndFixedByTheGauge) {
  const std::vector<Pose> poses = designed();
  const DriveVector truth(2e-3, -1e-3, 4e-3, -5e-3);
  const ArchiCalibrationResult a =
      calibrateArchi(archiModel(), readingsAt(archiModel(), poses, truth, 0.0, 1));
  const ArchiCalibrationResult b = calibrateArchi(
      archiModel(), readingsAt(archiModel(), poses, truth + DriveVector::Constant(3e-3), 0.0, 1));
  ASSERT_TRUE(a.ok() && b.ok()) << describe(a) << describe(b);
  // Readings rounded to the same counts only up to the shift: within the count, not exactly.
  EXPECT_LT((a.offsets - b.offsets).lpNorm<Eigen::Infinity>(), 2e-6);

  ASSERT_EQ(a.singular_values.size(), 4);
  EXPECT_LT(a.singular_values(3), 1e-12 * a.singular_values(0)) << "exactly null: nᵀ1 = 0";
  ASSERT_EQ(a.unobservable.size(), 1u);
  EXPECT_TRUE(a.unobservable[0].gauge);
  for (const double w : a.unobservable[0].weights) EXPECT_DOUBLE_EQ(w, 0.5);
  EXPECT_NE(describe(a).find("common offset"), std::string::npos);
}

// Relative to a drive homed by other means: that drive's offset is 0 with σ 0, the others its
// differences to it.
TEST(ArchiSelfCalibration, ReportsRelativeToAReferenceDrive) {
  const std::vector<Pose> poses = designed();
  const DriveVector truth(1e-3, -4e-3, 3e-3, 5e-3);
  ArchiCalibrationOptions options;
  options.gauge = OffsetGauge::kRelativeToDrive;
  options.reference_drive = 2;
  const ArchiCalibrationResult r =
      calibrateArchi(archiModel(), readingsAt(archiModel(), poses, truth, 3e-6, 5), options);
  ASSERT_TRUE(r.ok()) << describe(r);
  EXPECT_EQ(r.offsets[2], 0.0);
  EXPECT_EQ(r.offset_sigma[2], 0.0);
  const DriveVector expected = (truth.array() - truth[2]).matrix();
  EXPECT_LT((r.offsets - expected).lpNorm<Eigen::Infinity>(), 0.5e-3) << describe(r);
  EXPECT_GT(r.offset_sigma[0], 0.0);

  options.reference_drive = 4;
  EXPECT_EQ(
      calibrateArchi(archiModel(), readingsAt(archiModel(), poses, truth, 0.0, 5), options).status,
      CalibrationStatus::kInvalidOptions);
}

// Readings taken at one pose over and over see one combination of the offsets, not three.
TEST(ArchiSelfCalibration, RefusesOnePoseRepeated) {
  const std::vector<Pose> poses(20, Pose(1.1, -0.5, 0.3));
  const ArchiCalibrationResult r = calibrateArchi(
      archiModel(), readingsAt(archiModel(), poses, DriveVector(1e-3, 0, 0, -1e-3), 3e-6, 2));
  EXPECT_EQ(r.status, CalibrationStatus::kUnobservable) << describe(r);
  EXPECT_EQ(r.observable_rank, 1);
  EXPECT_EQ(r.unobservable.size(), 3u);  // the gauge and two more
  EXPECT_NE(r.reason.find("cannot tell"), std::string::npos);
}

// Moving along the rail only: every row of the closure depends on (y, θ) alone.
TEST(ArchiSelfCalibration, RefusesPosesThatDifferOnlyAlongTheRail) {
  std::vector<Pose> poses;
  for (int k = 0; k < 20; ++k) poses.emplace_back(0.9 + 0.02 * k, -0.5, 0.3);
  const ArchiCalibrationResult r =
      calibrateArchi(archiModel(), readingsAt(archiModel(), poses, DriveVector::Zero(), 3e-6, 3));
  EXPECT_EQ(r.status, CalibrationStatus::kUnobservable) << describe(r);
  EXPECT_EQ(r.observable_rank, 1);
}

// At θ = 0 both joint points hang at one height: the closure sees the pairs' relative shift
// (o3 + o4 − o1 − o2) only, never a pair's spread, however far y ranges.
TEST(ArchiSelfCalibration, PosesAtZeroThetaCannotSeeThePairSpreads) {
  std::vector<Pose> poses;
  for (int k = 0; k < 20; ++k) poses.emplace_back(1.1, -0.3 - 0.02 * k, 0.0);
  const ArchiCalibrationResult r =
      calibrateArchi(archiModel(), readingsAt(archiModel(), poses, DriveVector::Zero(), 0.0, 4));
  ASSERT_EQ(r.status, CalibrationStatus::kUnobservable) << describe(r);
  EXPECT_EQ(r.observable_rank, 1);
  const Eigen::Vector4d shift(-0.5, -0.5, 0.5, 0.5);
  for (const UnobservableDirection& u : r.unobservable) {
    const Eigen::Vector4d w(u.weights[0], u.weights[1], u.weights[2], u.weights[3]);
    EXPECT_LT(std::abs(w.dot(shift)), 1e-6) << describeDirection(u.weights, r.parameter_names);
  }
}

// The half width trades against the pairs' shift through 2d cos θ: a swing of a few degrees
// cannot separate them, the designed set can.
TEST(ArchiSelfCalibration, HalfWidthNeedsASpreadInTheta) {
  CalibrationPoseOptions narrow;
  narrow.theta_span = 4.0 * std::numbers::pi / 180.0;
  const std::vector<Pose> swing = designCalibrationPoses(archiModel(), narrow).poses;
  ASSERT_EQ(swing.size(), 30u);
  ArchiCalibrationOptions options;
  options.estimate_half_width = true;
  const DriveVector truth(1e-3, 2e-3, -3e-3, 0.0);
  const ArchiCalibrationResult r =
      calibrateArchi(archiModel(), readingsAt(archiModel(), swing, truth, 3e-6, 6), options);
  EXPECT_EQ(r.status, CalibrationStatus::kUnobservable) << describe(r);

  const ArchiCalibrationResult wide =
      calibrateArchi(archiModel(), readingsAt(archiModel(), designed(), truth, 3e-6, 6), options);
  ASSERT_TRUE(wide.ok()) << describe(wide);
  EXPECT_LT((wide.offsets - zeroMean(truth)).lpNorm<Eigen::Infinity>(), 0.5e-3);
}

TEST(ArchiSelfCalibration, RefusesTooFewReadings) {
  const std::vector<Pose> poses = designed(3);
  const ArchiCalibrationResult r =
      calibrateArchi(archiModel(), readingsAt(archiModel(), poses, DriveVector::Zero(), 0.0, 1));
  EXPECT_EQ(r.status, CalibrationStatus::kTooFewReadings) << describe(r);
  EXPECT_EQ(calibrateArchi(archiModel(), {}).status, CalibrationStatus::kTooFewReadings);
}

TEST(ArchiSelfCalibration, RefusesANotFiniteReadingNamingIt) {
  std::vector<DriveVector> readings =
      readingsAt(archiModel(), designed(), DriveVector::Zero(), 3e-6, 1);
  readings[7][2] = std::numeric_limits<double>::quiet_NaN();
  const ArchiCalibrationResult r = calibrateArchi(archiModel(), readings);
  EXPECT_EQ(r.status, CalibrationStatus::kNotFinite);
  EXPECT_EQ(r.reading, 7);
  EXPECT_NE(r.reason.find("reading 8"), std::string::npos) << r.reason;
}

TEST(ArchiSelfCalibration, RefusesAnUnreachableReadingNamingIt) {
  std::vector<DriveVector> readings =
      readingsAt(archiModel(), designed(), DriveVector::Zero(), 3e-6, 1);
  readings[4] = DriveVector(0.1, 2.0, 0.5, 1.5);  // pair 12 wider than two arms
  const ArchiCalibrationResult r = calibrateArchi(archiModel(), readings);
  EXPECT_EQ(r.status, CalibrationStatus::kUnreachable);
  EXPECT_EQ(r.reading, 4);
}

// The closure row: −n with n the unit left null vector of J_m, and the geometry columns
// against central differences of the inverse kinematics.
TEST(ArchiSelfCalibration, LoopClosureRowMatchesFiniteDifferences) {
  for (const Pose& pose : designed(10, 3)) {
    const Eigen::Matrix<double, 1, 6> row = loopClosureRow(archiModel(), pose);
    const DriveVector normal = -row.head<4>().transpose();
    EXPECT_NEAR(normal.norm(), 1.0, 1e-12);
    EXPECT_LT((normal.transpose() * ArchiKinematics(archiModel()).jacobian(pose)).norm(), 1e-12);
    const double h = 1e-6;
    for (const int column : {4, 5}) {
      ArchiModel plus = archiModel(), minus = archiModel();
      double& p = column == 4 ? plus.arm_length : plus.nacelle_half_width;
      double& m = column == 4 ? minus.arm_length : minus.nacelle_half_width;
      p += h;
      m -= h;
      DriveVector qp, qm;
      ASSERT_TRUE(ArchiKinematics(plus).inverse(pose, qp));
      ASSERT_TRUE(ArchiKinematics(minus).inverse(pose, qm));
      EXPECT_NEAR(row(column), -normal.dot(qp - qm) / (2.0 * h), 1e-7) << column;
    }
  }
}

// The design: inside the workspace with its margins, the same for a seed, every combination
// the closure can see seen.
TEST(ArchiCalibrationPoses, DesignIsInsideTheWorkspaceAndDeterministic) {
  CalibrationPoseOptions options;
  options.count = 30;
  options.seed = 42;
  const CalibrationPoseSet a = designCalibrationPoses(archiModel(), options);
  const CalibrationPoseSet b = designCalibrationPoses(archiModel(), options);
  options.seed = 43;
  const CalibrationPoseSet c = designCalibrationPoses(archiModel(), options);
  ASSERT_EQ(a.poses.size(), 30u);
  ASSERT_EQ(c.poses.size(), 30u);
  bool differs = false;
  const archi::ArchiWorkspace workspace(archiModel());
  for (std::size_t k = 0; k < a.poses.size(); ++k) {
    EXPECT_EQ(a.poses[k], b.poses[k]);
    differs = differs || a.poses[k] != c.poses[k];
    EXPECT_TRUE(workspace.check(a.poses[k], options.stroke_margin).ok()) << a.poses[k].transpose();
    if (k > 0) {
      EXPECT_LE(a.poses[k - 1].z(), a.poses[k].z()) << "sorted by θ";
    }
  }
  EXPECT_TRUE(differs);
  ASSERT_EQ(a.singular_values.size(), 5);
  EXPECT_GT(a.singular_values(4), 1e-2 * a.singular_values(0));
}

}  // namespace
}  // namespace nacelle::calibration
