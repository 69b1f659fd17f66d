// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/telemetry_recorder.hpp"

#include <chrono>
#include <stdexcept>

#include "distribution/force_distribution.hpp"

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

std::string TelemetryRecorder::header() {
  std::string h = "cycle,time,state,motion,strategy,blend";
  const auto four = [&](const std::string& name) {
    for (int i = 1; i <= 4; ++i) h += "," + name + std::to_string(i);
  };
  const auto three = [&](const std::string& name) {
    for (const char* axis : {"x", "y", "theta"}) h += "," + name + "_" + axis;
  };
  four("q");
  four("qdot");
  three("desired");
  three("pose");
  three("error");
  three("desired_velocity");
  three("velocity");
  three("acceleration");
  h += ",wrench_fx,wrench_fy,wrench_mz";
  four("F");
  for (const distribution::Strategy s : distribution::kAllStrategies)
    four("F_" + std::string(distribution::strategyName(s)) + "_");
  for (const distribution::Strategy s : distribution::kAllStrategies)
    four("null_" + std::string(distribution::strategyName(s)) + "_");
  for (const distribution::Strategy s : distribution::kAllStrategies)
    h += ",lambda_" + std::string(distribution::strategyName(s));
  h += ",fk_residual,wake_latency_us,compute_us";
  // DexTAR (zero for ARCHI): q, F… above hold its two motors (rad, N·m).
  h += ",delta,sigma,torque_asked1,torque_asked2,eta1,eta2,q_desired1,q_desired2,"
       "joint_error1,joint_error2,assembly_mode";
  return h;
}

std::string TelemetryRecorder::row(const link::TelemetrySample& s) {
  std::string line = std::to_string(s.cycle);
  add(line, s.time);
  line += "," + std::to_string(s.state) + "," + std::to_string(s.motion) + "," +
          std::to_string(s.strategy);
  add(line, s.blend);
  const auto put = [&](const double* v, int n) {
    for (int i = 0; i < n; ++i) add(line, v[i]);
  };
  put(s.q, 4);
  put(s.q_dot, 4);
  put(s.x_desired, 3);
  put(s.x, 3);
  put(s.error, 3);
  put(s.x_dot_desired, 3);
  put(s.x_dot, 3);
  put(s.x_ddot, 3);
  put(s.wrench, 3);
  put(s.applied, 4);
  for (const auto& f : s.strategy_forces) put(f, 4);
  for (const auto& n : s.strategy_null) put(n, 4);
  put(s.strategy_lambda, 3);
  add(line, s.fk_residual);
  add(line, s.wake_latency_us);
  add(line, s.compute_us);
  add(line, s.delta);
  add(line, s.sigma);
  put(s.torque, 2);
  put(s.eta, 2);
  put(s.q_desired, 2);
  put(s.joint_error, 2);
  line += "," + std::to_string(s.assembly_mode);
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
  std::fprintf(out_, "%s\n", header().c_str());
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
      const std::string line = row(s);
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
