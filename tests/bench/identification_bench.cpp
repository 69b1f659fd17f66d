// SPDX-License-Identifier: GPL-3.0-or-later
// ARCHI's identification: solving a 60 s run recorded at 2 kHz (issue 35's budget: 1 s), and
// designing the excitation.
//
//   build/default/tests/bench/nacelle_identification_bench
#include <benchmark/benchmark.h>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "experiment/archi_identification_run.hpp"
#include "identification/archi_excitation.hpp"
#include "identification/archi_identification.hpp"

namespace nacelle {
namespace {

const config::ArchiConfig& archiConfig() {
  static const config::ArchiConfig c = config::loadArchiConfig(config::defaultRobotConfig("archi"));
  return c;
}

/// 12 periods of 5 s of an excitation, run through the controller and the plant: 120 001
/// samples. A short design: the solve's cost does not depend on how well it is conditioned.
const identification::ArchiRecording& sixtySeconds() {
  static const identification::ArchiRecording r = [] {
    identification::ArchiExcitationOptions o;
    o.periods = 12;
    o.starts = 1;
    o.evaluations = 60;
    const auto& c = archiConfig();
    const identification::ArchiExcitationDesign d =
        identification::designArchiExcitation(c.model, o, 1u);
    return experiment::runArchiExcitation(c.model, c.control, c.plant, d.excitation,
                                          distribution::Strategy::kMinInfinityNorm)
        .recording;
  }();
  return r;
}

void BM_Solve60s(benchmark::State& state) {
  const identification::ArchiRecording& r = sixtySeconds();
  for (auto _ : state)
    benchmark::DoNotOptimize(identification::identifyArchi(archiConfig().model, r));
  state.counters["samples"] = static_cast<double>(r.time.size());
}
BENCHMARK(BM_Solve60s)->Name("identification/solve-60s-2kHz")->Unit(benchmark::kMillisecond);

void BM_DesignExcitation(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(
        identification::designArchiExcitation(archiConfig().model, {}, 1u).condition_number);
}
BENCHMARK(BM_DesignExcitation)
    ->Name("identification/design-excitation")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace nacelle

BENCHMARK_MAIN();
