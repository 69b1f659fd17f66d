// SPDX-License-Identifier: GPL-3.0-or-later
// The simulated ARCHI's costs per control cycle: plant step, controller step, and the paper's
// whole experiment per strategy (its real-time factor is 0.5 s of robot time over this).
//
//   build/default/tests/bench/nacelle_sim_bench
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <numbers>
#include <vector>

#include "bench/checking_cycles.hpp"
#include "config/archi_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "link/command_names.hpp"
#include "program/program_preview.hpp"
#include "rt/machine_rig.hpp"
#include "trajectory/archi_paper_move.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle {
namespace {

const config::ArchiConfig& archiConfig() {
  static const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  return c;
}

trajectory::CartesianMove paperMove() {
  return {archi::Pose(0.95, -0.5, std::numbers::pi / 2), archi::Pose(1.35, -0.65, 0.0),
          trajectory::MotionProfile(trajectory::ProfileKind::kSineRamp, 0.4)};
}

void BM_PlantStep(benchmark::State& state) {
  const auto& c = archiConfig();
  plant::ArchiPlant plant(c.model, c.plant, 1.0 / c.control.rate);
  plant.reset(archi::Pose(1.1, -0.55, 0.5));
  const archi::DriveVector force(20, -15, 10, -5);
  for (auto _ : state) {
    plant.step(force);
    if (std::abs(plant.trueVelocity().x()) > 1.0) plant.reset(archi::Pose(1.1, -0.55, 0.5));
  }
}
BENCHMARK(BM_PlantStep)->Name("plant/step");

/// The same with the drives' masses, frictions and gains set apart (simulation.plant:), where
/// the task mass is a full 3×3.
void BM_PlantStepUnequalDrives(benchmark::State& state) {
  const auto& c = archiConfig();
  plant::ArchiPlantSettings settings = c.plant;
  settings.values.carriage_mass = archi::DriveVector(2.9, 3.4, 3.15, 3.6);
  settings.values.viscous_friction = archi::DriveVector(6.0, 11.0, 8.0, 9.5);
  settings.values.force_gain = archi::DriveVector(1.0, 0.95, 1.04, 0.98);
  plant::ArchiPlant plant(c.model, settings, 1.0 / c.control.rate);
  plant.reset(archi::Pose(1.1, -0.55, 0.5));
  const archi::DriveVector force(20, -15, 10, -5);
  for (auto _ : state) {
    plant.step(force);
    if (std::abs(plant.trueVelocity().x()) > 1.0) plant.reset(archi::Pose(1.1, -0.55, 0.5));
  }
}
BENCHMARK(BM_PlantStepUnequalDrives)->Name("plant/step-unequal-drives");

void BM_ControllerStep(benchmark::State& state) {
  const auto& c = archiConfig();
  control::ArchiController controller(c.model, c.control);
  const archi::ArchiKinematics k(c.model);
  const trajectory::CartesianMove move = paperMove();
  std::vector<archi::DriveVector> qs;
  for (int n = 0; n < 800; ++n) {
    archi::DriveVector q;
    k.inverse(move.at(n * 5e-4).pose, q);
    qs.push_back(q);
  }
  controller.reset(qs[0]);
  std::size_t n = 0;
  for (auto _ : state) {
    const std::size_t i = n++ % qs.size();
    if (i == 0) controller.reset(qs[0]);
    benchmark::DoNotOptimize(
        controller.step(qs[i], archi::DriveVector::Zero(), move.at(static_cast<double>(i) * 5e-4)));
  }
}
BENCHMARK(BM_ControllerStep)->Name("controller/step-all-strategies");

void BM_MoveCheck(benchmark::State& state) {
  const auto& c = archiConfig();
  const archi::ArchiDynamics dynamics(c.model);
  const distribution::MinInfinityNorm min_inf;
  for (auto _ : state)
    benchmark::DoNotOptimize(trajectory::checkMove(paperMove(), dynamics, min_inf));
}
BENCHMARK(BM_MoveCheck)->Name("trajectory/check-paper-move")->Unit(benchmark::kMicrosecond);

void BM_RtCycleCheckingThePapersMove(benchmark::State& state) {
  // ARCHI's cycles from the one that receives the paper's move (from its start: no approach)
  // to the one that starts it: its check (~880 instants) runs 16 instants a cycle.
  testing::MachineRig rig;
  rig.run(2);
  rig.request(testing::command(link::CommandType::kEnable));
  link::Command to_start =
      testing::moveTo(trajectory::kArchiPaperStart.x(), trajectory::kArchiPaperStart.y(),
                      trajectory::kArchiPaperStart.z(), 1.0);
  rig.request(to_start);
  rig.runUntil(link::MachineState::kEnabled, 4000);
  const link::Command paper = link::presetCommand("archi-paper");
  const link::Command back = link::presetCommand("archi-paper-return");
  bool out = true;
  testing::timeCyclesWhileChecking(state, rig, [&] {
    out = !out;
    return out ? back : paper;
  });
}
BENCHMARK(BM_RtCycleCheckingThePapersMove)
    ->Name("archi/rt-cycle-checking-the-papers-move")
    ->Unit(benchmark::kMicrosecond);

/// Every cycle of the comparison the console's Compare runs on the paper's move (three runs,
/// each with its approach and return: 16 s of robot time, 32 000 cycles), timed one by one on
/// the thread's CPU clock. An iteration is one whole comparison on a fresh machine; the
/// simulation is deterministic, so each iteration runs the same cycles, and a cycle's own cost
/// is its least time over the iterations: what the host adds (an interrupt, the hypervisor, a
/// cold cache after another process) is never negative and seldom hits one cycle every time.
/// `worst_us` is the costliest cycle by that measure, what the issue's "worst compute under
/// 10 % of the period" (50 µs at 2 kHz) is about; `max_us` the slowest single timing, host
/// included; `p99_us` the 99th percentile of the cycles' own costs.
void BM_RtCycleThroughTheComparison(benchmark::State& state) {
  const link::Command compare = link::experimentCommand("strategy-comparison", "archi-paper");
  std::vector<double> own;  // by cycle, the least over the iterations
  double max_us = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    testing::MachineRig rig;
    rig.run(2);
    rig.request(testing::command(link::CommandType::kEnable));
    if (rig.request(compare).status != link::ReplyStatus::kAccepted)
      state.SkipWithError("comparison refused");
    state.ResumeTiming();
    for (std::size_t cycle = 0; rig.status().experiment.state == link::ExperimentState::kRunning;
         ++cycle) {
      timespec a{}, b{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
      rig.run(1);
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
      const double us = static_cast<double>(b.tv_sec - a.tv_sec) * 1e6 +
                        static_cast<double>(b.tv_nsec - a.tv_nsec) * 1e-3;
      max_us = std::max(max_us, us);
      if (cycle >= own.size())
        own.push_back(us);
      else
        own[cycle] = std::min(own[cycle], us);
    }
  }
  if (own.empty()) return;
  const auto worst = std::max_element(own.begin(), own.end());
  state.counters["worst_us"] = *worst;
  state.counters["worst_cycle"] = static_cast<double>(worst - own.begin());
  state.counters["max_us"] = max_us;
  std::sort(own.begin(), own.end());
  state.counters["p99_us"] = own[own.size() * 99 / 100];
  state.counters["cycles"] = static_cast<double>(own.size());
}
BENCHMARK(BM_RtCycleThroughTheComparison)
    ->Name("archi/rt-cycle-through-the-papers-comparison")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

/// A 20-step program: the paper's move and its return, with dwells and strategy changes,
/// checked and previewed for every strategy (the budget: 50 ms).
void BM_ProgramPreview(benchmark::State& state) {
  const auto& c = archiConfig();
  const archi::ArchiDynamics dynamics(c.model);
  std::string steps;
  const char* strategies[] = {"two-arm", "min-2", "min-inf"};
  for (int i = 0; i < 5; ++i)
    steps +=
        "  - move: {pose: [1.35, -0.65, 0.0], duration: 0.4}\n  - dwell: 0.2\n"
        "  - move: {pose: [0.95, -0.5, 1.5707963267948966], duration: 0.6}\n"
        "  - strategy: {name: " +
        std::string(strategies[i % 3]) + "}\n";
  const program::Program p = config::parseProgram(
      "format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n" + steps, "bench");
  const archi::Pose start = trajectory::archiPaperMove().from();
  for (auto _ : state) {
    const program::ProgramPreview v = program::previewArchiProgram(p, dynamics, start);
    if (!v.ok) state.SkipWithError(v.problem.c_str());
    benchmark::DoNotOptimize(v.total[0].peak_force);
  }
  state.counters["steps"] = static_cast<double>(p.steps.size());
}
BENCHMARK(BM_ProgramPreview)->Name("program/preview-20-steps")->Unit(benchmark::kMillisecond);

/// The paper's move under min-inf as a study cell runs it: only the applied strategy solved
/// (range 1), and as the console's comparison runs it, all three solved each cycle (range 0).
void BM_PaperExperiment(benchmark::State& state) {
  const auto& c = archiConfig();
  experiment::MoveExperimentSettings settings;
  settings.strategy = distribution::Strategy::kMinInfinityNorm;
  settings.all_strategies = state.range(0) == 0;
  experiment::MoveRun run;
  for (auto _ : state) {
    experiment::runArchiMove(c.model, c.control, c.plant, paperMove(), settings, run);
    benchmark::DoNotOptimize(run.summary.peak_force);
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      0.5 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperExperiment)
    ->Name("experiment/archi-paper-all-strategies")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperExperiment)
    ->Name("experiment/archi-paper-one-strategy")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nacelle

BENCHMARK_MAIN();
