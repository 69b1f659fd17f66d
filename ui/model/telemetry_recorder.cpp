// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/telemetry_recorder.hpp"

#include <chrono>
#include <stdexcept>

namespace nacelle::ui {
namespace {

void add(std::string& line, double value) {
  char text[32];
  std::snprintf(text, sizeof text, ",%.9g", value);
  line += text;
}

}  // namespace

TelemetryRecorder::~TelemetryRecorder() {
  if (recording()) stop();
}

std::string TelemetryRecorder::header(const std::vector<link::ChannelInfo>& channels) {
  std::string h = "cycle,time,state,motion,wake_latency_us,compute_us";
  for (const link::ChannelInfo& c : channels) {
    h += "," + c.name;
    if (!c.unit.empty()) h += "[" + c.unit + "]";
  }
  return h;
}

std::string TelemetryRecorder::row(const link::TelemetrySample& s, std::size_t channels) {
  std::string line = std::to_string(s.cycle);
  add(line, s.time);
  line += "," + std::to_string(s.state) + "," + std::to_string(s.motion);
  add(line, s.wake_latency_us);
  add(line, s.compute_us);
  for (std::size_t i = 0; i < channels && i < link::kMaxChannels; ++i) add(line, s.channels[i]);
  return line;
}

void TelemetryRecorder::start(const std::filesystem::path& file, const link::LinkClient& client) {
  if (recording()) stop();
  out_ = std::fopen(file.c_str(), "w");
  if (out_ == nullptr) throw std::runtime_error(file.string() + ": cannot create the file");
  file_ = file;
  summary_ = RecordingSummary{};
  samples_ = 0;
  stop_ = false;
  const std::vector<link::ChannelInfo> channels = client.channels();
  channel_count_ = channels.size();
  std::fprintf(out_, "%s\n", header(channels).c_str());
  thread_ = std::thread(&TelemetryRecorder::run, this, client.telemetry(true));
}

void TelemetryRecorder::run(link::TelemetryReader reader) {
  link::TelemetrySample s;
  while (true) {
    const bool finishing = stop_.load(std::memory_order_acquire);
    while (reader.next(s)) {
      if (summary_.samples == 0) summary_.first_cycle = s.cycle;
      summary_.last_cycle = s.cycle;
      ++summary_.samples;
      const std::string line = row(s, channel_count_);
      if (std::fputs(line.c_str(), out_) < 0 || std::fputc('\n', out_) == EOF)
        summary_.write_error = true;
      samples_.store(summary_.samples, std::memory_order_relaxed);
    }
    summary_.missed = reader.missed();
    if (finishing) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

RecordingSummary TelemetryRecorder::stop() {
  if (!recording()) return summary_;
  stop_.store(true, std::memory_order_release);
  thread_.join();
  if (std::fflush(out_) != 0) summary_.write_error = true;
  if (std::fclose(out_) != 0) summary_.write_error = true;
  out_ = nullptr;
  return summary_;
}

}  // namespace nacelle::ui
