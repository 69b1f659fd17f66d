// SPDX-License-Identifier: GPL-3.0-or-later
// The console's live plot at full load: 12 channels × 2 kHz × 10 s (240 000 samples) in one
// plot, replotted whole (axes, legend, graphs); and one GUI tick as the console runs it (33 ms
// of samples appended, the columns trimmed, the graph layer repainted). Offscreen.
// Goal: a replot under 8 ms.
//
//   QT_QPA_PLATFORM=offscreen build/default/tests/bench/nacelle_plot_bench
#include <benchmark/benchmark.h>

#include <QApplication>
#include <cmath>
#include <memory>

#include "plots/live_plot.hpp"

namespace {

using nacelle::ui::LivePlot;

constexpr int kChannels = 12;
constexpr double kRate = 2000.0;

std::unique_ptr<LivePlot> fullPlot(double& t) {
  std::vector<LivePlot::Channel> channels;
  for (int c = 0; c < kChannels; ++c)
    channels.push_back({QString("c%1").arg(c), QColor::fromHsv(c * 30, 200, 230)});
  auto plot = std::make_unique<LivePlot>("load", "-", channels);
  plot->resize(1200, 400);
  plot->show();
  double values[kChannels];
  for (t = 0.0; t < 10.0; t += 1.0 / kRate) {
    for (int c = 0; c < kChannels; ++c)
      values[c] = std::sin(2 * M_PI * (0.5 + 0.1 * c) * t) + 0.01 * c;
    plot->append(t, values);
  }
  plot->endBatch();
  return plot;
}

void BM_Replot(benchmark::State& state) {
  double t = 0.0;
  const auto plot = fullPlot(t);
  for (auto _ : state) plot->replotNow();
  state.counters["samples"] = static_cast<double>(plot->sampleCount(0) * kChannels);
  state.counters["points"] = static_cast<double>(plot->pointCount(0) * kChannels);
}
BENCHMARK(BM_Replot)->Name("plot/replot-12ch-2kHz-10s")->Unit(benchmark::kMillisecond);

void BM_GuiTick(benchmark::State& state) {
  double t = 0.0;
  const auto plot = fullPlot(t);
  double values[kChannels];
  for (auto _ : state) {
    for (int n = 0; n < 66; ++n, t += 1.0 / kRate) {  // 33 ms at 2 kHz
      for (int c = 0; c < kChannels; ++c) values[c] = std::sin(2 * M_PI * (0.5 + 0.1 * c) * t);
      plot->append(t, values);
    }
    plot->endBatch();  // what the console's tick does: repaint the graph layer, or queue all
    QApplication::processEvents();
  }
}
BENCHMARK(BM_GuiTick)->Name("plot/tick-append-trim-replot")->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
