// SPDX-License-Identifier: GPL-3.0-or-later
// The study engine's own cost per cell: one cell through StudyEngine::runGroup (the plant
// draw, the CSV row; for ARCHI also the move check every cell starts with) against the bare
// experiment it wraps (runArchiMove, runCrossing), the same cell both ways. The overhead
// benchmarks run the two alternately in each iteration, in alternating order, so a noisy host
// (other builds on its cores) slows both alike, and report overhead_pct = 100 (engine − bare)
// / bare. ARCHI's is given twice: against the experiment alone (/0: the move check counts as
// overhead) and against the move check and the experiment (/1: the engine's own machinery).
//
//   build/default/tests/bench/nacelle_study_bench
#include <benchmark/benchmark.h>

#include <time.h>

#include <numbers>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "experiment/dextar_crossing_experiment.hpp"
#include "sim/study_engine.hpp"
#include "sim/study_file.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle {
namespace {

/// The paper's move under min-inf, one cell of one group.
const char* const kArchiStudy =
    "format: nacelle-study\nversion: 1\nrobot: archi\nseed: 1\n"
    "moves:\n  start: [0.95, -0.5, 1.5707963267948966]\n"
    "  grid:\n    x: {from: 1.35, to: 1.35, count: 1}\n    y: {from: -0.65, to: -0.65, count: 1}\n"
    "    theta: 0\n"
    "durations: [0.4]\nprofiles: [sine-ramp]\nstrategies: [min-inf]\n";

/// The paper's crossing (0.8 s, η = 0) with nacelle-rt's tracker, one cell.
const char* const kDextarStudy =
    "format: nacelle-study\nversion: 1\nrobot: dextar\n"
    "durations: [0.8]\neta:\n  magnitudes: [0]\n  signs: [1]\ntrackers: [coasting]\n";

std::unique_ptr<sim::StudyEngine> engine(const char* text, const char* robot) {
  return sim::makeStudyEngine(sim::parseStudy(text, "bench"),
                              config::defaultRobotConfig(robot).string());
}

/// The ARCHI cell as the engine runs it, without the engine: the same move, plant and settings,
/// after the same move check if `check`.
void bareArchiCell(experiment::MoveRun& run, bool check = false) {
  static const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  const trajectory::CartesianMove move(
      archi::Pose(0.95, -0.5, std::numbers::pi / 2), archi::Pose(1.35, -0.65, 0.0),
      trajectory::MotionProfile(trajectory::ProfileKind::kSineRamp, 0.4));
  if (check) {
    static const archi::ArchiDynamics dynamics(c.model);
    static const distribution::MinInfinityNorm min_inf;
    benchmark::DoNotOptimize(trajectory::checkMove(move, dynamics, min_inf).ok());
  }
  experiment::MoveExperimentSettings settings;
  settings.strategy = distribution::Strategy::kMinInfinityNorm;
  settings.all_strategies = false;
  experiment::runArchiMove(c.model, c.control, c.plant, move, settings, run);
  benchmark::DoNotOptimize(run.summary.peak_force);
}

void bareDextarCell() {
  static const config::DextarConfig c =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  plant::FiveBarPlantParameters plant = c.plant;
  plant.loop_stiffness = c.compliant_loop ? c.loop_stiffness : 0.0;
  experiment::CrossingSettings settings;
  settings.duration = 0.8;
  settings.crossing_time = 0.375 * 0.8;
  const experiment::CrossingRun run = experiment::runCrossing(c.model, c.control, plant, settings);
  benchmark::DoNotOptimize(run.summary.max_joint_error_deg);
}

void BM_ArchiCellEngine(benchmark::State& state) {
  const auto e = engine(kArchiStudy, "archi");
  for (auto _ : state) benchmark::DoNotOptimize(e->runGroup(0));
}
BENCHMARK(BM_ArchiCellEngine)->Name("study/archi-cell-engine")->Unit(benchmark::kMillisecond);

void BM_ArchiCellBare(benchmark::State& state) {
  experiment::MoveRun run;
  for (auto _ : state) bareArchiCell(run);
}
BENCHMARK(BM_ArchiCellBare)->Name("study/archi-cell-bare")->Unit(benchmark::kMillisecond);

void BM_DextarCellEngine(benchmark::State& state) {
  const auto e = engine(kDextarStudy, "dextar");
  for (auto _ : state) benchmark::DoNotOptimize(e->runGroup(0));
}
BENCHMARK(BM_DextarCellEngine)->Name("study/dextar-cell-engine")->Unit(benchmark::kMillisecond);

void BM_DextarCellBare(benchmark::State& state) {
  for (auto _ : state) bareDextarCell();
}
BENCHMARK(BM_DextarCellBare)->Name("study/dextar-cell-bare")->Unit(benchmark::kMillisecond);

/// The thread's CPU time (s): unlike the wall clock, it does not count the time other
/// processes on the host take the core away.
double threadSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Engine and bare cell alternately; the figures are the totals of each over the iterations
/// (thread CPU time).
template <typename Bare>
void overhead(benchmark::State& state, const sim::StudyEngine& e, Bare bare) {
  double engine_s = 0.0, bare_s = 0.0;
  bool engine_first = true;
  for (auto _ : state) {
    for (int k = 0; k < 2; ++k) {
      const bool engine_now = (k == 0) == engine_first;
      const double t0 = threadSeconds();
      if (engine_now) {
        benchmark::DoNotOptimize(e.runGroup(0));
      } else {
        bare();
      }
      (engine_now ? engine_s : bare_s) += threadSeconds() - t0;
    }
    engine_first = !engine_first;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["engine_ms"] = 1e3 * engine_s / n;
  state.counters["bare_ms"] = 1e3 * bare_s / n;
  state.counters["overhead_pct"] = 100.0 * (engine_s - bare_s) / bare_s;
}

void BM_ArchiEngineOverhead(benchmark::State& state) {
  const auto e = engine(kArchiStudy, "archi");
  experiment::MoveRun run;
  const bool check = state.range(0) == 1;
  overhead(state, *e, [&run, check] { bareArchiCell(run, check); });
}
BENCHMARK(BM_ArchiEngineOverhead)
    ->Name("study/archi-engine-overhead")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

void BM_DextarEngineOverhead(benchmark::State& state) {
  const auto e = engine(kDextarStudy, "dextar");
  overhead(state, *e, [] { bareDextarCell(); });
}
BENCHMARK(BM_DextarEngineOverhead)
    ->Name("study/dextar-engine-overhead")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

}  // namespace
}  // namespace nacelle

BENCHMARK_MAIN();
