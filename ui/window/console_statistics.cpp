// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/console_statistics.hpp"

#include <time.h>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cstdio>

namespace nacelle::ui {
namespace {

constexpr int kProbeMs = 10;

double percentile(std::vector<float> values, double p) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

ConsoleStatistics::ConsoleStatistics(const QString& file, QObject* parent) : QObject(parent) {
  wall_.start();
  since_probe_.start();
  cpu_start_ms_ = threadCpuMs();
  probe_.setTimerType(Qt::PreciseTimer);
  probe_.setInterval(kProbeMs);
  connect(&probe_, &QTimer::timeout, this, &ConsoleStatistics::probe);
  probe_.start();
  loop_latency_ms_.reserve(200000);
  if (!file.isEmpty()) {
    writer_.setInterval(1000);
    connect(&writer_, &QTimer::timeout, this, [this, file] { write(file); });
    writer_.start();
  }
}

double ConsoleStatistics::threadCpuMs() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

void ConsoleStatistics::probe() {
  const double late = static_cast<double>(since_probe_.nsecsElapsed()) * 1e-6 - kProbeMs;
  since_probe_.restart();
  const double clamped = std::max(0.0, late);
  loop_latency_ms_.push_back(static_cast<float>(clamped));
  ++histogram_[std::min(kBins - 1, static_cast<std::size_t>(clamped / kBinMs))];
}

bool ConsoleStatistics::write(const QString& file) const {
  const double wall_ms = static_cast<double>(wall_.nsecsElapsed()) * 1e-6;
  QJsonObject j;
  j["seconds"] = 1e-3 * wall_ms;
  j["frames"] = static_cast<double>(frames_);
  j["fps"] = wall_ms > 0 ? 1e3 * static_cast<double>(frames_) / wall_ms : 0.0;
  const double cpu_ms = threadCpuMs() - cpu_start_ms_;
  j["gui_thread_busy"] = wall_ms > 0 ? cpu_ms / wall_ms : 0.0;
  j["gui_thread_cpu_ms"] = cpu_ms;
  j["event_loop_latency_ms_p50"] = percentile(loop_latency_ms_, 0.5);
  j["event_loop_latency_ms_p99"] = percentile(loop_latency_ms_, 0.99);
  j["event_loop_latency_ms_max"] = loop_latency_ms_.empty()
                                       ? 0.0
                                       : static_cast<double>(*std::max_element(
                                             loop_latency_ms_.begin(), loop_latency_ms_.end()));
  // Counts of the event loop's latency per bin of kBinMs: a bench subtracts two of them for the
  // percentiles of the stretch between.
  QJsonArray histogram;
  for (const std::uint64_t count : histogram_) histogram.append(static_cast<double>(count));
  j["event_loop_latency_bin_ms"] = kBinMs;
  j["event_loop_latency_histogram"] = histogram;
  // Written whole, then renamed: a reader never sees half a file.
  QFile out(file + ".part");
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate)) return false;
  if (out.write(QJsonDocument(j).toJson(QJsonDocument::Compact)) <= 0) return false;
  out.close();
  // POSIX rename replaces the old file in one step.
  return std::rename(QFile::encodeName(file + ".part").constData(),
                     QFile::encodeName(file).constData()) == 0;
}

}  // namespace nacelle::ui
