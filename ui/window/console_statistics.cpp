#include "window/console_statistics.hpp"

#include <time.h>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>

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

ConsoleStatistics::ConsoleStatistics(QObject* parent) : QObject(parent) {
  wall_.start();
  since_probe_.start();
  cpu_start_ms_ = threadCpuMs();
  probe_.setTimerType(Qt::PreciseTimer);
  probe_.setInterval(kProbeMs);
  connect(&probe_, &QTimer::timeout, this, &ConsoleStatistics::probe);
  probe_.start();
  loop_latency_ms_.reserve(200000);
}

double ConsoleStatistics::threadCpuMs() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

void ConsoleStatistics::probe() {
  const double late = static_cast<double>(since_probe_.nsecsElapsed()) * 1e-6 - kProbeMs;
  since_probe_.restart();
  loop_latency_ms_.push_back(static_cast<float>(std::max(0.0, late)));
}

bool ConsoleStatistics::write(const QString& file) const {
  const double wall_ms = static_cast<double>(wall_.nsecsElapsed()) * 1e-6;
  QJsonObject j;
  j["seconds"] = 1e-3 * wall_ms;
  j["frames"] = static_cast<double>(frames_);
  j["fps"] = wall_ms > 0 ? 1e3 * static_cast<double>(frames_) / wall_ms : 0.0;
  j["gui_thread_busy"] = wall_ms > 0 ? (threadCpuMs() - cpu_start_ms_) / wall_ms : 0.0;
  j["event_loop_latency_ms_p50"] = percentile(loop_latency_ms_, 0.5);
  j["event_loop_latency_ms_p99"] = percentile(loop_latency_ms_, 0.99);
  j["event_loop_latency_ms_max"] = loop_latency_ms_.empty()
                                       ? 0.0
                                       : static_cast<double>(*std::max_element(
                                             loop_latency_ms_.begin(), loop_latency_ms_.end()));
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate)) return false;
  return out.write(QJsonDocument(j).toJson()) > 0;
}

}  // namespace nacelle::ui
