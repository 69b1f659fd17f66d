// SPDX-License-Identifier: GPL-3.0-or-later
// A control step's worth of core calls makes no heap allocation.
//
// Two guards: this executable interposes malloc and friends (glibc lets a program define them
// and reach the real ones as __libc_*), so any heap allocation from any code in the guarded
// region is counted, in every build type; and Eigen's own malloc guard is switched off around
// the same region, which asserts in builds with assertions on.
#include <gtest/gtest.h>

#include <atomic>

#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "control/archi_controller.hpp"
#include "control/five_bar_controller.hpp"
#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "link/command_names.hpp"
#include "plant/archi_plant.hpp"
#include "plant/five_bar_plant.hpp"
#include "robots/archi/archi_forward_kinematics.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "rt/machine_rig.hpp"
#include "support/test_robot.hpp"
#include "trajectory/cartesian_move.hpp"
#include "trajectory/crossing_trajectory.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  count();
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : 12;
}
}

namespace nacelle {
namespace {

class AllocationGuard {
 public:
  AllocationGuard() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~AllocationGuard() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long allocations() const { return g_allocations.load(); }
};

TEST(NoAllocation, TheCounterSeesAnAllocation) {
  // The guard must be able to fail.
  long seen = 0;
  {
    AllocationGuard guard;
    std::vector<int> escaped(16);
    asm volatile("" : : "g"(escaped.data()) : "memory");  // keep the allocation
    seen = guard.allocations();
  }
  EXPECT_GE(seen, 1);
}

TEST(NoAllocation, ArchiControlStepCoreCalls) {
  const archi::ArchiModel& model = testing::archiModel();
  const archi::ArchiKinematics kinematics(model);
  const archi::ArchiForwardKinematics forward(model);
  const archi::ArchiWorkspace workspace(model);
  distribution::TwoArmLike two_arm(10.0);
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  const distribution::ForceDistribution* strategies[] = {&two_arm, &min2, &min_inf};
  distribution::DistributionResult results[3];

  // The paper's move, sampled at 2 kHz: 800 cycles of estimate → statics → all strategies.
  const archi::Pose start(0.95, -0.5, std::numbers::pi / 2), goal(1.35, -0.65, 0.0);
  archi::DriveVector q, q_previous;
  ASSERT_TRUE(kinematics.inverse(start, q_previous));
  archi::Pose estimate = start;
  double checksum = 0.0;
  long allocations = 0;
  {
    AllocationGuard guard;
    for (int cycle = 0; cycle < 800; ++cycle) {
      const double s = cycle / 799.0;
      const archi::Pose target = start + s * (goal - start);
      if (!workspace.check(target).ok()) break;
      kinematics.inverse(target, q);
      const archi::ForwardSolution fk = forward.leastSquares(q, estimate);
      estimate = fk.pose;
      const archi::DriveJacobian jm = kinematics.jacobian(estimate);
      const archi::Pose velocity =
          archi::ArchiKinematics::nacelleVelocity(jm, (q - q_previous) * 2000.0);
      q_previous = q;
      const distribution::DriveStatics statics =
          distribution::archiStatics(kinematics.jacobianParts(estimate));
      const archi::Wrench wrench = 15.0 * velocity;
      for (int k = 0; k < 3; ++k) strategies[k]->distribute(statics, wrench, results[k]);
      checksum += results[2].max_abs;
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(checksum, 0.0);  // the loop did real work
}

TEST(NoAllocation, ControllerAndPlantCycles) {
  // A whole control cycle of the simulated robot: plant step, sensor read, controller step
  // with every strategy, a strategy switch and its blend, gains and preload changes.
  const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  plant::ArchiPlant plant(c.model, c.plant, 1.0 / c.control.rate);
  control::ArchiController controller(c.model, c.control);
  const trajectory::CartesianMove move(
      archi::Pose(0.95, -0.5, std::numbers::pi / 2), archi::Pose(1.35, -0.65, 0.0),
      trajectory::MotionProfile(trajectory::ProfileKind::kSineRamp, 0.4));
  ASSERT_TRUE(plant.reset(move.from()));
  ASSERT_TRUE(controller.reset(plant.feedback().position));
  long allocations = 0;
  double checksum = 0.0;
  {
    AllocationGuard guard;
    for (int n = 0; n < 900; ++n) {
      if (n == 200) controller.selectStrategy(distribution::Strategy::kMinInfinityNorm, 0.05);
      if (n == 400) controller.setPreload(20.0);
      if (n == 500) controller.setGains(20.0, 0.9);
      const plant::DriveFeedback feedback = plant.feedback();
      const control::ControlOutput& out =
          controller.step(feedback.position, feedback.velocity, move.at(n / c.control.rate));
      plant.step(out.applied);
      checksum += out.applied.norm();
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(checksum, 0.0);
  EXPECT_TRUE(plant.healthy());
}

TEST(NoAllocation, FiveBarControllerAndPlantCyclesThroughTheSingularity) {
  // The DexTAR cycle across both crossings: SVD, blend, general model, η, plant KKT solve.
  const config::DextarConfig c = config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  plant::FiveBarPlant plant(c.model, c.plant, 1.0 / c.control.rate);
  control::FiveBarController controller(c.model, c.control);
  const trajectory::CrossingTrajectory path =
      trajectory::CrossingTrajectory::paper(controller.kinematics().axisSingularPoint());
  ASSERT_TRUE(plant.reset(path.at(0.0).position));
  ASSERT_TRUE(controller.reset(plant.measuredAngles(), 1));
  long allocations = 0;
  double checksum = 0.0;
  double min_delta = 1.0;
  {
    AllocationGuard guard;
    for (int n = 0; n < 800; ++n) {
      if (n == 250) controller.setOverconstraint(five_bar::Joints(-1.0, 1.0));
      if (n == 450) controller.setGains(12.0, 0.9);
      const trajectory::PathPoint p = path.at(n / c.control.rate);
      const control::FiveBarControlOutput& out = controller.step(
          plant.measuredAngles(), control::FiveBarDesired{p.position, p.velocity, p.acceleration});
      plant.step(out.applied);
      checksum += out.applied.norm();
      min_delta = std::min(min_delta, std::abs(out.delta));
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(checksum, 0.0);
  EXPECT_LT(min_delta, 0.01);  // the guarded cycles did go through the singular zone
}

TEST(NoAllocation, RtMachineCyclesWithCommands) {
  // nacelle-rt's cycle: commands of every kind (accepted, rejected, a move checked over many
  // cycles, a jog, an e-stop), events and telemetry, the simulated drives.
  testing::MachineRig rig;
  rig.run(5);
  long allocations = 0;
  {
    AllocationGuard guard;
    rig.request(testing::command(link::CommandType::kEnable));
    rig.request(testing::moveTo(1.1, -0.55, 1.0, 0.5));  // checked, accepted
    rig.request(testing::moveTo(1.1, -0.95, 1.0, 0.5));  // rejected: busy
    rig.run(1200);
    rig.request(testing::moveTo(1.1, -0.95, 1.0, 0.5));  // rejected: unreachable
    rig.request(link::settingsCommand({{"strategy", 2}}));
    link::Command jog = testing::command(link::CommandType::kJog);
    jog.velocity = 0.1;
    rig.request(jog);
    rig.run(100);
    rig.run(600);  // the jog ramps down to hold
    // The current pose to a nearby one, once per strategy.
    link::Command compare = link::experimentCommand("strategy-comparison", "");
    compare.pose[0] = 1.15;
    compare.pose[1] = -0.55;
    compare.pose[2] = 1.2;
    compare.duration = 0.4;
    rig.request(compare);
    rig.run(20000);
    rig.request(testing::command(link::CommandType::kEstop));
    rig.run(400);
    rig.request(testing::command(link::CommandType::kReset));
    rig.request(testing::command(link::CommandType::kEnable));
    rig.pressEstopWord();  // the slot-free e-stop, read every cycle
    rig.run(400);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(rig.machine_.state(), link::MachineState::kEstop);
  EXPECT_TRUE(rig.machine_.drivesOff());
  EXPECT_EQ(rig.status().experiment.state, link::ExperimentState::kDone)
      << rig.status().experiment.text;
  EXPECT_GT(rig.segment_->events.published(), 5u);
}

TEST(NoAllocation, DextarMachineCyclesWithCommands) {
  // DexTAR's cycle: enable, the crossing preset through the singularity, η and blend changes,
  // a rejected move, a jog stopped at the singular zone, an e-stop.
  testing::DextarRig rig;
  rig.run(5);
  long allocations = 0;
  {
    AllocationGuard guard;
    rig.request(testing::command(link::CommandType::kEnable));
    rig.request(link::presetCommand("dextar-crossing"));
    rig.run(900);
    rig.request(testing::moveTo(0.0, 0.05, 0.0, 1.0));  // rejected: through the singularity
    rig.request(link::settingsCommand({{"eta1", -1.0}, {"eta2", 1.0}}));
    rig.request(link::settingsCommand({{"epsilon", 0.04}, {"alpha", 4.0}}));
    link::Command jog = testing::command(link::CommandType::kJog);
    jog.axis = 1;
    jog.velocity = -0.1;
    for (int i = 0; i < 40; ++i) {
      rig.request(jog);
      rig.run(20);
    }
    rig.request(testing::command(link::CommandType::kEstop));
    rig.run(300);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(rig.machine_.state(), link::MachineState::kEstop);
  EXPECT_TRUE(rig.machine_.drivesOff());
  // The crossing completed; the jog ended at the zone in a controlled stop.
  EXPECT_EQ(rig.status().motions_completed, 1u);
  EXPECT_GT(rig.segment_->events.published(), 5u);
}

/// An identification excitation of `coordinates` (ARCHI 3, DexTAR 2) sent and started: two
/// harmonics a coordinate, at rest at t = 0, a few mm/s.
template <class Rig>
void sendExcitation(Rig& rig, int coordinates, double period, int periods) {
  for (int c = 0; c < coordinates; ++c) {
    link::Command series = testing::command(link::CommandType::kExcitationSeries);
    series.axis = c;
    series.count = 2;
    series.series[0][0] = 0.02;
    series.series[0][1] = -0.02;
    series.series[1][0] = 0.01;
    series.series[1][1] = -0.005;
    rig.request(series);
  }
  link::Command excite = testing::command(link::CommandType::kExcite);
  const link::Status at = rig.status();
  excite.pose[0] = at.pose[0];
  excite.pose[1] = at.pose[1];
  excite.pose[2] = coordinates == 3 ? at.pose[2] : 0.0;
  excite.duration = period;
  excite.count = periods;
  excite.profile = 2;
  rig.request(excite);
}

TEST(NoAllocation, RtMachinesRunAnIdentificationExcitation) {
  // The series sent, the excitation checked over its period, run, aborted, run to its end:
  // ARCHI's (checked a slice a cycle) and DexTAR's (checked in the cycle that receives it).
  testing::MachineRig archi_rig(archi::Pose(1.15, -0.55, 0.0));
  testing::DextarRig dextar_rig;
  archi_rig.run(5);
  dextar_rig.run(5);
  long allocations = 0;
  {
    AllocationGuard guard;
    archi_rig.request(testing::command(link::CommandType::kEnable));
    archi_rig.run(100);
    sendExcitation(archi_rig, 3, 1.0, 2);
    archi_rig.run(1000);
    archi_rig.request(testing::command(link::CommandType::kAbort));
    archi_rig.run(1000);
    sendExcitation(archi_rig, 3, 1.0, 1);
    archi_rig.run(2500);
    dextar_rig.request(testing::command(link::CommandType::kEnable));
    dextar_rig.run(100);
    sendExcitation(dextar_rig, 2, 0.8, 1);
    dextar_rig.run(1000);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(archi_rig.status().motions_completed, 1u) << "the second excitation ran to its end";
  EXPECT_EQ(dextar_rig.status().motions_completed, 1u);
}

TEST(NoSystemCall, RtMachineCyclesUnderStrictSeccomp) {
  // In a child process under seccomp strict mode any system call but read, write and exit
  // kills the process: the cycles below must finish without one (allocations, locks that
  // sleep, IO and clock reads that leave the vDSO would all be caught).
  testing::MachineRig rig;
  rig.run(5);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::prctl(PR_SET_SECCOMP, SECCOMP_MODE_STRICT) != 0) ::syscall(SYS_exit, 3);
    rig.request(testing::command(link::CommandType::kEnable));
    rig.request(testing::moveTo(1.1, -0.55, 1.0, 0.5));
    rig.run(1200);
    rig.request(testing::moveTo(1.1, -0.95, 1.0, 0.5));
    rig.request(testing::command(link::CommandType::kEstop));
    rig.run(400);
    rig.request(testing::command(link::CommandType::kReset));
    rig.request(testing::command(link::CommandType::kEnable));
    rig.run(100);
    sendExcitation(rig, 3, 1.0, 1);  // an identification excitation, checked and run
    rig.run(2500);
    rig.pressEstopWord();
    rig.run(400);
    ::syscall(
        SYS_exit,
        rig.machine_.state() == link::MachineState::kEstop && rig.machine_.drivesOff() ? 0 : 4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_FALSE(WIFSIGNALED(status))
      << "killed by signal " << WTERMSIG(status) << ": the cycle made a forbidden system call";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(NoSystemCall, DextarMachineCyclesUnderStrictSeccomp) {
  // DexTAR's cycles, the crossing through the singularity and an e-stop, under seccomp strict.
  testing::DextarRig rig;
  rig.run(5);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::prctl(PR_SET_SECCOMP, SECCOMP_MODE_STRICT) != 0) ::syscall(SYS_exit, 3);
    rig.request(testing::command(link::CommandType::kEnable));
    rig.request(link::presetCommand("dextar-crossing"));
    rig.run(900);
    rig.request(testing::moveTo(0.0, 0.05, 0.0, 1.0));  // refused: through the singularity
    rig.request(testing::command(link::CommandType::kEstop));
    rig.run(300);
    const bool ok = rig.machine_.state() == link::MachineState::kEstop &&
                    rig.machine_.drivesOff() && rig.status().motions_completed == 1;
    ::syscall(SYS_exit, ok ? 0 : 4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_FALSE(WIFSIGNALED(status))
      << "killed by signal " << WTERMSIG(status) << ": the cycle made a forbidden system call";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace nacelle
