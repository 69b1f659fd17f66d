// SPDX-License-Identifier: GPL-3.0-or-later
// ns per solve of each distribution strategy, of kinematics + J_m, and of the closed-form
// min-inf solver against the GLPK LP on the same problems.
//
//   build/default/tests/bench/nacelle_core_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "robots/archi/archi_forward_kinematics.hpp"
#include "support/lp_min_infinity_norm.hpp"
#include "support/test_robot.hpp"

namespace nacelle {
namespace {

struct Problem {
  archi::Pose pose;
  distribution::DriveStatics statics;
  archi::Wrench wrench;
};

const std::vector<Problem>& problems() {
  static const std::vector<Problem> set = [] {
    std::vector<Problem> out;
    const archi::ArchiKinematics k(testing::archiModel());
    testing::RandomArchiPoses poses(99);
    for (int i = 0; i < 1024; ++i) {
      const archi::Pose x = poses.next();
      out.push_back(
          {x, distribution::archiStatics(k.jacobianParts(x)), poses.nextWrench(100.0, 10.0)});
    }
    return out;
  }();
  return set;
}

template <class Strategy>
void BM_Distribute(benchmark::State& state) {
  const Strategy strategy;
  distribution::DistributionResult r;
  std::size_t i = 0;
  for (auto _ : state) {
    const Problem& p = problems()[i++ & 1023];
    strategy.distribute(p.statics, p.wrench, r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Distribute<distribution::TwoArmLike>)->Name("distribute/two-arm");
BENCHMARK(BM_Distribute<distribution::MinEuclideanNorm>)->Name("distribute/min-2");
BENCHMARK(BM_Distribute<distribution::MinInfinityNorm>)->Name("distribute/min-inf");

void BM_MinInfinityNormLp(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    const Problem& p = problems()[i++ & 1023];
    benchmark::DoNotOptimize(testing::lpMinInfinityNorm(p.statics.jm, p.wrench, false));
  }
}
BENCHMARK(BM_MinInfinityNormLp)->Name("distribute/min-inf-glpk-simplex");

void BM_InverseKinematicsAndJacobian(benchmark::State& state) {
  const archi::ArchiKinematics k(testing::archiModel());
  archi::DriveVector q;
  std::size_t i = 0;
  for (auto _ : state) {
    const Problem& p = problems()[i++ & 1023];
    k.inverse(p.pose, q);
    const archi::DriveJacobian jm = k.jacobian(p.pose);
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(jm);
  }
}
BENCHMARK(BM_InverseKinematicsAndJacobian)->Name("kinematics/inverse+jm");

void BM_StaticsFromPose(benchmark::State& state) {
  const archi::ArchiKinematics k(testing::archiModel());
  std::size_t i = 0;
  for (auto _ : state) {
    const Problem& p = problems()[i++ & 1023];
    benchmark::DoNotOptimize(distribution::archiStatics(k.jacobianParts(p.pose)));
  }
}
BENCHMARK(BM_StaticsFromPose)->Name("kinematics/statics");

void BM_ForwardTracking(benchmark::State& state) {
  // The control loop's case: least squares from the previous cycle's estimate.
  const archi::ArchiKinematics k(testing::archiModel());
  const archi::ArchiForwardKinematics fk(testing::archiModel());
  std::vector<archi::DriveVector> qs;
  for (const Problem& p : problems()) {
    archi::DriveVector q;
    k.inverse(p.pose, q);
    qs.push_back(q);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t n = i++ & 1023;
    const archi::Pose guess = problems()[n].pose + archi::Pose(1e-5, -1e-5, 1e-5);
    benchmark::DoNotOptimize(fk.leastSquares(qs[n], guess));
  }
}
BENCHMARK(BM_ForwardTracking)->Name("kinematics/forward-least-squares");

void BM_StaticsAndEveryStrategy(benchmark::State& state) {
  // What the RT cycle pays for distribution: statics once, then all three strategies.
  const archi::ArchiKinematics k(testing::archiModel());
  const distribution::TwoArmLike two_arm;
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  distribution::DistributionResult r[3];
  std::size_t i = 0;
  for (auto _ : state) {
    const Problem& p = problems()[i++ & 1023];
    const distribution::DriveStatics s = distribution::archiStatics(k.jacobianParts(p.pose));
    two_arm.distribute(s, p.wrench, r[0]);
    min2.distribute(s, p.wrench, r[1]);
    min_inf.distribute(s, p.wrench, r[2]);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_StaticsAndEveryStrategy)->Name("cycle/statics+all-strategies");

}  // namespace
}  // namespace nacelle

BENCHMARK_MAIN();
