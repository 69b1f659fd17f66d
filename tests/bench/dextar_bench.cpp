// SPDX-License-Identifier: GPL-3.0-or-later
// DexTAR's costs per 1 ms control cycle: the plant step (rigid: 10 RK4 sub-steps of the KKT
// system; compliant, the shipped configuration: the chain springs, at k_eff × 1 and × 10, whose
// sub-steps follow the stiffness), the multi-model controller step far from and inside the singular
// zone, a whole nacelle-rt cycle during the crossing, and the cycle that checks a move command (the
// check runs inside one cycle, so it must stay well under the period).
//
//   build/default/tests/bench/nacelle_dextar_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "bench/checking_cycles.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "control/five_bar_controller.hpp"
#include "experiment/dextar_crossing_experiment.hpp"
#include "link/command_names.hpp"
#include "plant/five_bar_plant.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle {
namespace {

const config::DextarConfig& dextar() {
  static const config::DextarConfig c =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  return c;
}

void BM_PlantStep(benchmark::State& state) {
  plant::FiveBarPlantParameters p = dextar().plant;
  p.loop_stiffness = 0.1 * static_cast<double>(state.range(0)) * dextar().loop_stiffness;
  plant::FiveBarPlant plant(dextar().model, p, 1e-3);
  state.counters["substeps"] = plant.substeps();
  const five_bar::Point start(0.0, 0.12);
  plant.reset(start);
  const five_bar::Joints torque(0.05, -0.05);
  for (auto _ : state) {
    if (!plant.step(torque) || plant.state().x.y() < 0.1) plant.reset(start);
  }
}
// Arg: k_eff in tenths of the budget's (0: rigid links).
BENCHMARK(BM_PlantStep)->Name("dextar/plant-step-1ms")->Arg(0)->Arg(10)->Arg(100);

void BM_ControllerStep(benchmark::State& state) {
  // range(0): 0 far from the singularity (general model), 1 inside the zone (τ* only).
  control::FiveBarController controller(dextar().model, dextar().control);
  const five_bar::FiveBarKinematics& k = controller.kinematics();
  const five_bar::Point c =
      state.range(0) == 0 ? five_bar::Point(0.0, 0.13) : k.axisSingularPoint();
  five_bar::Joints q;
  k.inverse(c, q);
  controller.reset(q, 1);
  const control::FiveBarDesired desired{c, five_bar::Point(0.0, -0.3), five_bar::Point::Zero()};
  for (auto _ : state) benchmark::DoNotOptimize(controller.step(q, desired).applied);
}
BENCHMARK(BM_ControllerStep)->Name("dextar/controller-step")->Arg(0)->Arg(1);

void BM_CrossingExperiment(benchmark::State& state) {
  for (auto _ : state) {
    const experiment::CrossingRun run = experiment::runCrossing(
        dextar().model, dextar().control, dextar().plant, experiment::CrossingSettings{});
    benchmark::DoNotOptimize(run.summary.max_joint_error_deg);
  }
}
BENCHMARK(BM_CrossingExperiment)
    ->Name("dextar/crossing-experiment-1s")
    ->Unit(benchmark::kMillisecond);

void BM_RtCycleDuringCrossing(benchmark::State& state) {
  testing::DextarRig rig;
  rig.run(2);
  rig.request(testing::command(link::CommandType::kEnable));
  const link::Command preset = link::presetCommand("dextar-crossing");
  for (auto _ : state) {
    state.PauseTiming();
    if (rig.machine_.state() != link::MachineState::kMoving) rig.request(preset);
    state.ResumeTiming();
    rig.run(1);
  }
}
BENCHMARK(BM_RtCycleDuringCrossing)->Name("dextar/rt-cycle-during-crossing");

void BM_RtCycleCheckingAMove(benchmark::State& state) {
  // The cycles from the one that receives a move command to the one that starts it: its check
  // (reach, zone, Type 1, torque at ~420 instants) runs a slice a cycle.
  testing::DextarRig rig;
  rig.run(2);
  rig.request(testing::command(link::CommandType::kEnable));
  const link::Command away = testing::moveTo(0.02, 0.13, 0.0, 0.5, 2);
  const link::Command back = testing::moveTo(0.0, 0.15, 0.0, 0.5, 2);
  bool out = true;
  testing::timeCyclesWhileChecking(state, rig, [&] {
    out = !out;
    return out ? back : away;
  });
}
BENCHMARK(BM_RtCycleCheckingAMove)
    ->Name("dextar/rt-cycle-checking-a-move")
    ->Unit(benchmark::kMicrosecond);

void BM_RtCycleCheckingAnExcitation(benchmark::State& state) {
  // The cycles from the one that receives an identification excitation (kExcite) to the one
  // that starts it: its whole period checked (reach, zone, Type 1, motor speed and torque at
  // 64 H = 256 instants for the design's 4 harmonics), a slice a cycle.
  testing::DextarRig rig;
  rig.run(2);
  rig.request(testing::command(link::CommandType::kEnable));
  rig.run(50);
  link::Command series = testing::command(link::CommandType::kExcitationSeries);
  series.count = 4;
  const double a[4] = {0.02, -0.01, 0.005, -0.015},
               b[4] = {0.01, 0.004, -0.002, -0.003};  // at rest: Σa = 0, Σ h b = 0
  for (int c = 0; c < 2; ++c) {
    series.axis = c;
    for (int h = 0; h < 4; ++h) {
      series.series[0][h] = a[h];
      series.series[1][h] = b[h];
    }
    rig.request(series);
  }
  link::Command excite = testing::command(link::CommandType::kExcite);
  excite.pose[0] = 0.0;
  excite.pose[1] = 0.15;
  excite.duration = 1.0;
  excite.count = 1;
  excite.profile = 4;
  testing::timeCyclesWhileChecking(state, rig, [&] { return excite; });
}
BENCHMARK(BM_RtCycleCheckingAnExcitation)
    ->Name("dextar/rt-cycle-checking-an-excitation")
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace nacelle

BENCHMARK_MAIN();
