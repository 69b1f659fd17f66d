// SPDX-License-Identifier: GPL-3.0-or-later
// Moves are checked along their whole path, and a refusal says when and which limit.
#include <gtest/gtest.h>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "support/test_robot.hpp"
#include "trajectory/five_bar_move_check.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle::trajectory {
namespace {

using archi::Pose;

MoveVerdict check(const Pose& from, const Pose& to, double duration) {
  const archi::ArchiDynamics dynamics(testing::archiModel());
  return checkMove(CartesianMove(from, to, MotionProfile(ProfileKind::kSineRamp, duration)),
                   dynamics, distribution::MinInfinityNorm());
}

const Pose kStart(0.95, -0.5, std::numbers::pi / 2), kGoal(1.35, -0.65, 0.0);

/// Issue 39 item 8: `nacelle-sim run move --from 0.95,-0.5,1.5708 --to 1.15,-0.6,0.1
/// --duration 0.4 --accel-fraction F` ran at F = 0.001 with a 1 173 N peak drive force.
CartesianMove issueMove(double acceleration_fraction) {
  return {Pose(0.95, -0.5, 1.5708), Pose(1.15, -0.6, 0.1),
          MotionProfile(ProfileKind::kSineRamp, 0.4, acceleration_fraction)};
}

/// The largest share of its checked force and speed limits any drive needs along `move`, by
/// brute force: the check's own model at `samples` evenly spaced instants, blind to the
/// profile's phases. What the check must agree with, however short a phase.
struct DensePeaks {
  double force_share = 0.0, speed_share = 0.0;
};
DensePeaks densePeaks(const CartesianMove& move, const archi::ArchiDynamics& dynamics,
                      const distribution::ForceDistribution& distribution,
                      const MoveCheckOptions& options, int samples = 200000) {
  const archi::ArchiModel& model = dynamics.kinematics().model();
  DensePeaks peaks;
  for (int n = 0; n <= samples; ++n) {
    const CartesianSetpoint sp = move.at(move.duration() * n / samples);
    const archi::JacobianParts parts = dynamics.kinematics().jacobianParts(sp.pose);
    const archi::DriveVector speed = parts.jm * sp.velocity;
    const archi::Wrench wrench =
        dynamics.inverseDynamics(parts.jm, sp.pose, sp.velocity, sp.acceleration);
    distribution::DistributionResult forces;
    distribution.distribute(distribution::archiStatics(parts), wrench, forces);
    for (int i = 0; i < 4; ++i) {
      const archi::DriveLimits& limits = model.drives[static_cast<std::size_t>(i)];
      const double need = std::abs(forces.forces[i]) + model.viscous_friction * std::abs(speed[i]) +
                          model.coulomb_friction;
      peaks.force_share =
          std::max(peaks.force_share, need / (options.force_margin * limits.max_force));
      peaks.speed_share = std::max(peaks.speed_share,
                                   std::abs(speed[i]) / (options.speed_margin * limits.max_speed));
    }
  }
  return peaks;
}

TEST(MoveCheck, PaperMoveIsWithinEveryLimit) {
  const MoveVerdict v = check(kStart, kGoal, 0.4);
  EXPECT_TRUE(v.ok()) << describe(v);
}

TEST(MoveCheck, TooFastRefusedForDriveSpeedWithTime) {
  const MoveVerdict v = check(kStart, kGoal, 0.3);
  ASSERT_EQ(v.fault, MoveFault::kDriveSpeed) << describe(v);
  EXPECT_GT(v.time, 0.0);
  EXPECT_LT(v.time, 0.3);
  EXPECT_GT(v.value, 2.5);
  EXPECT_NE(describe(v).find("m/s, limit 2.500 m/s"), std::string::npos) << describe(v);
}

TEST(MoveCheck, ShortHardMoveRefusedForDriveForce) {
  // 5 cm in 25 ms: slow drives, huge acceleration.
  const MoveVerdict v = check(Pose(1.1, -0.55, 0.0), Pose(1.15, -0.55, 0.0), 0.025);
  ASSERT_EQ(v.fault, MoveFault::kDriveForce) << describe(v);
  EXPECT_NE(describe(v).find("N, limit 675.0 N"), std::string::npos) << describe(v);
}

TEST(MoveCheck, BadGoalIsReportedAsTheGoal) {
  // The path would meet other limits on its way; the refusal names the goal's own fault.
  const MoveVerdict v = check(Pose(1.1, -0.55, 0.0), Pose(1.1, -0.15, 0.0), 2.0);
  ASSERT_EQ(v.fault, MoveFault::kPose) << describe(v);
  EXPECT_EQ(v.pose_verdict.fault, archi::PoseFault::kNearFlatArm);
  EXPECT_EQ(v.time, 2.0);
  EXPECT_NE(describe(v).find("at t = 2.0000 s"), std::string::npos) << describe(v);
}

TEST(MoveCheck, MarginCrossedOnlyMidwayIsRefused) {
  // Nearly half a turn with flattish arms: both ends are valid, but at θ = π/2 the joint B34 rises
  // d = 55 mm and its arms fall under the 10° margin.
  const Pose from(1.0, -0.2, 0.0), to(1.0, -0.2, 3.0);  // inside θ's range (±π)
  const archi::ArchiWorkspace workspace(testing::archiModel());
  ASSERT_TRUE(workspace.check(from).ok());
  ASSERT_TRUE(workspace.check(to).ok());
  const MoveVerdict v = check(from, to, 3.0);
  ASSERT_EQ(v.fault, MoveFault::kPose) << describe(v);
  EXPECT_EQ(v.pose_verdict.fault, archi::PoseFault::kNearFlatArm);
  EXPECT_GT(v.time, 0.3);
  EXPECT_LT(v.time, 1.5);
}

TEST(MoveCheck, BadRequestsRefused) {
  EXPECT_EQ(check(kStart, Pose(1.0, std::nan(""), 0.0), 1.0).fault, MoveFault::kBadRequest);
  EXPECT_EQ(check(kStart, kGoal, 0.0).fault, MoveFault::kBadRequest);
}

TEST(MoveCheck, TheStrategyThatWillRunTheMoveDecidesTheForceLimit) {
  // Min-inf needs less peak force than min-2 for the same motion, so shortening a move makes
  // min-2 refuse it first: there is a duration that min-inf accepts and min-2 refuses.
  const archi::ArchiDynamics dynamics(testing::archiModel());
  double separating = 0.0;
  for (double duration = 0.2; duration > 0.01 && separating == 0.0; duration *= 0.97) {
    const CartesianMove move(Pose(1.1, -0.55, 0.3), Pose(1.2, -0.6, -0.3),
                             MotionProfile(ProfileKind::kSineRamp, duration));
    MoveCheckOptions force_only;
    force_only.speed_margin = 100.0;  // look at forces alone
    const MoveVerdict two = checkMove(move, dynamics, distribution::MinEuclideanNorm(), force_only);
    const MoveVerdict inf = checkMove(move, dynamics, distribution::MinInfinityNorm(), force_only);
    if (two.fault == MoveFault::kDriveForce) {
      EXPECT_TRUE(inf.ok()) << describe(inf);
      separating = duration;
    }
  }
  EXPECT_GT(separating, 0.0);
}

TEST(MoveCheck, IssueMoveWithAThousandthAccelFractionIsRefusedForDriveForce) {
  // Its 0.4 ms acceleration phase fell between two 0.5 ms samples and the check saw a cruise.
  const archi::ArchiDynamics dynamics(testing::archiModel());
  const distribution::TwoArmLike two_arm;
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  for (const distribution::ForceDistribution* strategy :
       {static_cast<const distribution::ForceDistribution*>(&two_arm),
        static_cast<const distribution::ForceDistribution*>(&min2),
        static_cast<const distribution::ForceDistribution*>(&min_inf)}) {
    const MoveVerdict v = checkMove(issueMove(0.001), dynamics, *strategy);
    ASSERT_EQ(v.fault, MoveFault::kDriveForce)
        << distribution::strategyName(strategy->strategy()) << ": " << describe(v);
    EXPECT_LT(v.time, 0.4e-3) << "in the acceleration phase: " << describe(v);
    EXPECT_GT(v.value, v.limit);
  }
}

TEST(MoveCheck, VerdictAgreesWithTheDensePeakAtEveryAccelFraction) {
  // The check samples the profile's own phases, so its verdict is the one a brute-force
  // evaluation 200 000 samples deep gives, from thirds down to a phase shorter than a sample.
  const archi::ArchiDynamics dynamics(testing::archiModel());
  const distribution::MinInfinityNorm min_inf;
  const MoveCheckOptions options;
  int refused = 0, allowed = 0;
  for (const double fraction : {0.5, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001}) {
    const CartesianMove move = issueMove(fraction);
    const DensePeaks dense = densePeaks(move, dynamics, min_inf, options);
    const MoveVerdict v = checkMove(move, dynamics, min_inf, options);
    const std::string what = "fraction " + std::to_string(fraction) + ": dense force share " +
                             std::to_string(dense.force_share) + ", speed share " +
                             std::to_string(dense.speed_share) + "; check: " + describe(v);
    if (dense.force_share > 1.0 || dense.speed_share > 1.0) {
      EXPECT_TRUE(v.fault == MoveFault::kDriveForce || v.fault == MoveFault::kDriveSpeed) << what;
      ++refused;
    } else if (dense.force_share < 0.99 && dense.speed_share < 0.99) {
      EXPECT_TRUE(v.ok()) << what;  // and no more cautious than its sampling needs
      ++allowed;
    }
  }
  // The sweep spans the limit: some fractions pass, the short phases do not.
  EXPECT_GT(refused, 0);
  EXPECT_GT(allowed, 0);
}

TEST(MoveCheck, ProfileWithAnAbsurdAccelFractionIsRefusedHoweverItWasMade) {
  // Defence in depth: whatever input check let such a profile through, the move check still
  // sees its acceleration phase, however short.
  const archi::ArchiDynamics dynamics(testing::archiModel());
  for (const double fraction : {1e-3, 1e-6}) {
    const MoveVerdict v = checkMove(issueMove(fraction), dynamics, distribution::MinInfinityNorm());
    EXPECT_TRUE(v.fault == MoveFault::kDriveForce || v.fault == MoveFault::kDriveSpeed)
        << "fraction " << fraction << ": " << describe(v);
  }
  // So short that no double lies inside it (t_a underflows): a jump to the cruise speed.
  const MoveVerdict jump = checkMove(issueMove(5e-324), dynamics, distribution::MinInfinityNorm());
  EXPECT_FALSE(jump.ok()) << describe(jump);
}

TEST(CheckInstants, EveryPieceOfEveryPhaseIsSampledHoweverShort) {
  for (const double fraction : {1.0 / 3.0, 0.5, 1e-3, 1e-6}) {
    const MotionProfile profile(ProfileKind::kSineRamp, 0.4, fraction);
    const ProfileBreakpoints b = profile.breakpoints();
    CheckInstants instants(profile, 800);
    std::vector<double> t;
    for (double at = 0.0; instants.next(at);) t.push_back(at);
    ASSERT_LE(t.size(), std::size_t{801 + CheckInstants::kMaxPhaseSamples});
    EXPECT_EQ(t.front(), 0.0);
    EXPECT_EQ(t.back(), 0.4);
    for (std::size_t i = 1; i < t.size(); ++i) EXPECT_LT(t[i - 1], t[i]) << "ascending, each once";
    for (int piece = 0; piece + 1 < b.count; ++piece) {
      const double begin = b.t[static_cast<std::size_t>(piece)];
      const double end = b.t[static_cast<std::size_t>(piece + 1)];
      EXPECT_NE(std::find(t.begin(), t.end(), begin), t.end()) << "breakpoint " << begin;
      EXPECT_GE(std::count_if(t.begin(), t.end(), [&](double x) { return x >= begin && x < end; }),
                kSamplesPerPiece)
          << "fraction " << fraction << " piece " << piece;
    }
  }
}

TEST(CheckInstants, AllowanceCoversAPeakBetweenTwoSamplesOfAPiece) {
  // A piece is at most half a half sine: its peak is at most half a spacing, π/4K of the
  // sine's phase, from a sample.
  EXPECT_GE(kBetweenSamplesAllowance, 1.0 / std::cos(std::numbers::pi / (4 * kSamplesPerPiece)));
  EXPECT_LT(kBetweenSamplesAllowance, 1.01) << "no more cautious than the sampling needs";
}

/// DexTAR's check with the shipped robot, from the crossing's start in assembly mode +1.
struct Dextar {
  config::DextarConfig config = config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  control::FiveBarController controller{config.model, config.control};
  FiveBarCheckLimits limits() const {
    FiveBarCheckLimits l;
    l.zone = config.control.alpha * config.control.epsilon;
    return l;
  }
  /// 2.8 cm in 0.4 s, the way nacelle-rt's move commands go.
  static CartesianMove move(double acceleration_fraction) {
    return {Pose(0.0, 0.15, 0.0), Pose(0.02, 0.13, 0.0),
            MotionProfile(ProfileKind::kSineRamp, 0.4, acceleration_fraction)};
  }
  FiveBarMoveFault check(const CartesianMove& m, double* fail_time = nullptr) const {
    char why[160];
    double t = 0.0;
    const FiveBarMoveFault fault =
        checkFiveBarMove(controller, m, 1, limits(), why, sizeof why, &t);
    if (fail_time) *fail_time = t;
    return fault;
  }
  /// The largest torque share of the checked limit along `m`, by brute force.
  double denseTorqueShare(const CartesianMove& m, int samples = 200000) const {
    double peak = 0.0;
    for (int n = 0; n <= samples; ++n) {
      const CartesianSetpoint s = m.at(m.duration() * n / samples);
      five_bar::Joints torque = five_bar::Joints::Zero();
      controller.inverseDynamics(
          control::FiveBarDesired{s.pose.head<2>(), s.velocity.head<2>(), s.acceleration.head<2>()},
          torque);
      peak = std::max(peak, torque.cwiseAbs().maxCoeff());
    }
    return peak / (limits().torque_share * controller.settings().torque_limit);
  }
};

TEST(FiveBarMoveCheck, MoveWithAThousandthAccelFractionIsRefusedForTorque) {
  // 200 samples 2 ms apart stepped over a 0.4 ms acceleration phase.
  const Dextar d;
  ASSERT_EQ(d.check(Dextar::move(1.0 / 3.0)), FiveBarMoveFault::kNone);
  double t = 0.0;
  EXPECT_EQ(d.check(Dextar::move(0.001), &t), FiveBarMoveFault::kTorque);
  EXPECT_LT(t, 0.4e-3) << "in the acceleration phase";
  EXPECT_EQ(d.check(Dextar::move(1e-6)), FiveBarMoveFault::kTorque);
  EXPECT_EQ(d.check(Dextar::move(5e-324)), FiveBarMoveFault::kTorque) << "a jump in speed";
}

TEST(FiveBarMoveCheck, VerdictAgreesWithTheDensePeakAtEveryAccelFraction) {
  const Dextar d;
  int refused = 0, allowed = 0;
  for (const double fraction : {0.5, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001}) {
    const CartesianMove move = Dextar::move(fraction);
    const double dense = d.denseTorqueShare(move);
    const FiveBarMoveFault fault = d.check(move);
    if (dense > 1.0) {
      EXPECT_EQ(fault, FiveBarMoveFault::kTorque) << "fraction " << fraction << ": dense " << dense;
      ++refused;
    } else if (dense < 0.99) {
      EXPECT_EQ(fault, FiveBarMoveFault::kNone) << "fraction " << fraction << ": dense " << dense;
      ++allowed;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(allowed, 0);
}

TEST(FiveBarMoveCheck, ASlicedCheckGivesTheWholeChecksVerdictAtTheSameInstant) {
  // nacelle-rt checks a slice per cycle: the verdict must not depend on the slices.
  const Dextar d;
  const CartesianMove moves[] = {
      Dextar::move(1.0 / 3.0),  // allowed
      Dextar::move(0.001),      // torque, in its short phase
      {Pose(0.0, 0.15, 0.0), Pose(0.5, 0.5, 0.0), MotionProfile(ProfileKind::kQuintic, 1.0)}};
  int faults = 0;
  for (const CartesianMove& move : moves)
    for (const int slice : {1, 7, 32}) {
      FiveBarMoveChecker whole, sliced;
      whole.start(d.controller, move, 1, d.limits());
      ASSERT_TRUE(whole.advance(std::numeric_limits<int>::max()));
      sliced.start(d.controller, move, 1, d.limits());
      int calls = 1;
      while (!sliced.advance(slice)) ++calls;
      const FiveBarMoveChecker::Verdict &a = whole.verdict(), &b = sliced.verdict();
      EXPECT_EQ(a.fault, b.fault) << "slice " << slice;
      EXPECT_EQ(a.fail_time, b.fail_time) << "slice " << slice;
      EXPECT_STREQ(a.why, b.why) << "slice " << slice;
      EXPECT_EQ(a.peak_torque, b.peak_torque) << "slice " << slice;
      if (a.ok()) {
        EXPECT_GE(calls, 400 / slice) << "every instant, " << slice << " a call";
      }
      faults += a.ok() ? 0 : 1;
    }
  EXPECT_EQ(faults, 6) << "two of the three moves are refused, for torque and for reach";
  EXPECT_EQ(d.check(moves[2]), FiveBarMoveFault::kPose);
}

}  // namespace
}  // namespace nacelle::trajectory
