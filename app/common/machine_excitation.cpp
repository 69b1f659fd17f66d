// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/machine_excitation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace nacelle::identify {

namespace id = identification;

double approachDuration(const double* from, const double* to, double speed) {
  const double distance = std::hypot(to[0] - from[0], to[1] - from[1]);
  return std::max(
      {1.0, 1.875 * distance / speed, 1.875 * std::abs(to[2] - from[2]) / (10.0 * speed)});
}

std::vector<link::Command> excitationCommands(const trajectory::FourierCoefficients& a,
                                              const trajectory::FourierCoefficients& b,
                                              const double (&start)[3], double period,
                                              int periods) {
  std::vector<link::Command> commands;
  for (Eigen::Index c = 0; c < a.rows(); ++c) {
    link::Command series{};
    series.type = link::CommandType::kExcitationSeries;
    series.axis = static_cast<std::int32_t>(c);
    series.count = static_cast<std::int32_t>(a.cols());
    for (Eigen::Index h = 0; h < a.cols(); ++h) {
      series.series[0][h] = a(c, h);
      series.series[1][h] = b(c, h);
    }
    commands.push_back(series);
  }
  link::Command excite{};
  excite.type = link::CommandType::kExcite;
  for (int i = 0; i < 3; ++i) excite.pose[i] = start[i];
  excite.duration = period;
  excite.count = periods;
  excite.profile = static_cast<std::int32_t>(a.cols());
  commands.push_back(excite);
  return commands;
}

ExcitationChannels::ExcitationChannels(const std::vector<link::ChannelInfo>& table, int drives,
                                       const char* applied, const char* mode)
    : drives_(drives) {
  const auto bind = [&](const std::string& name) {
    const int i = link::channelIndex(table, name);
    if (i < 0) missing_ += (missing_.empty() ? "" : ", ") + name;
    return i;
  };
  for (int i = 0; i < drives; ++i) {
    q_[i] = bind("q" + std::to_string(i + 1));
    applied_[i] = bind(applied + std::to_string(i + 1));
  }
  if (mode != nullptr) mode_ = bind(mode);
}

ExcitationChannels ExcitationChannels::archi(const std::vector<link::ChannelInfo>& table) {
  return ExcitationChannels(table, 4, "F", nullptr);
}

ExcitationChannels ExcitationChannels::fiveBar(const std::vector<link::ChannelInfo>& table) {
  return ExcitationChannels(table, 2, "torque", "assembly_mode");
}

ExcitationSample ExcitationChannels::read(const link::TelemetrySample& s) const noexcept {
  ExcitationSample e;
  e.cycle = s.cycle;
  e.time = s.time;
  e.excitation_period = s.excitation_period;
  const auto value = [&](int i) { return i >= 0 ? s.channels[i] : std::nan(""); };
  for (int i = 0; i < drives_; ++i) {
    e.q[i] = value(q_[i]);
    e.applied[i] = value(applied_[i]);
  }
  const double mode = value(mode_);
  e.assembly_mode = std::abs(mode) <= 1e6 ? static_cast<std::int32_t>(mode) : 0;  // NaN: 0
  return e;
}

std::string recordingGap(const std::vector<ExcitationSample>& samples, const std::string& what) {
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k].cycle != samples[k - 1].cycle + 1)
      return what + "'s recording has a gap after cycle " + std::to_string(samples[k - 1].cycle);
  return {};
}

id::ArchiRecording archiRecording(const std::vector<ExcitationSample>& samples, double period) {
  id::ArchiRecording r;
  r.period = period;
  for (const ExcitationSample& s : samples) {
    r.time.push_back(static_cast<double>(s.cycle - samples.front().cycle) * period);
    r.position.emplace_back(s.q[0], s.q[1], s.q[2], s.q[3]);
    r.force.emplace_back(s.applied[0], s.applied[1], s.applied[2], s.applied[3]);
  }
  return r;
}

id::FiveBarRecording fiveBarRecording(const std::vector<ExcitationSample>& samples, double period) {
  id::FiveBarRecording r;
  r.period = period;
  r.assembly_mode = samples.empty() ? 1 : samples.front().assembly_mode;
  for (const ExcitationSample& s : samples) {
    r.time.push_back(static_cast<double>(s.cycle - samples.front().cycle) * period);
    r.position.emplace_back(s.q[0], s.q[1]);
    r.torque.emplace_back(s.applied[0], s.applied[1]);
  }
  return r;
}

bool saveRecordingCsv(const std::filesystem::path& file,
                      const std::vector<ExcitationSample>& samples, int drives) {
  std::ofstream csv(file);
  csv << "time_s";
  for (int i = 1; i <= drives; ++i) csv << ",q" << i;
  for (int i = 1; i <= drives; ++i) csv << ",applied" << i;
  csv << ",cycle,excitation_period,assembly_mode\n";
  char number[32];
  for (const ExcitationSample& s : samples) {
    std::snprintf(number, sizeof number, "%.6f", s.time);
    csv << number;
    for (int i = 0; i < drives; ++i) {
      std::snprintf(number, sizeof number, ",%.17g", s.q[i]);
      csv << number;
    }
    for (int i = 0; i < drives; ++i) {
      std::snprintf(number, sizeof number, ",%.17g", s.applied[i]);
      csv << number;
    }
    csv << ',' << s.cycle << ',' << s.excitation_period << ',' << s.assembly_mode << '\n';
  }
  return static_cast<bool>(csv);
}

std::vector<ExcitationSample> readRecordingCsv(const std::filesystem::path& file, int drives,
                                               std::string& why) {
  std::ifstream csv(file);
  if (!csv) {
    why = file.string() + ": cannot be read";
    return {};
  }
  std::string expected = "time_s";
  for (int i = 1; i <= drives; ++i) expected += ",q" + std::to_string(i);
  for (int i = 1; i <= drives; ++i) expected += ",applied" + std::to_string(i);
  expected += ",cycle,excitation_period,assembly_mode";
  std::string line;
  if (!std::getline(csv, line) || line != expected) {
    why =
        file.string() + ": not a recording of this robot (its first line must be " + expected + ")";
    return {};
  }
  std::vector<ExcitationSample> samples;
  const std::size_t columns = 1 + 2 * static_cast<std::size_t>(drives) + 3;
  for (int number = 2; std::getline(csv, line); ++number) {
    if (line.empty()) continue;
    std::vector<double> v;
    const char* p = line.c_str();
    char* end = nullptr;
    while (true) {
      const double x = std::strtod(p, &end);
      if (end == p) break;
      v.push_back(x);
      p = end;
      if (*p != ',') break;
      ++p;
    }
    bool finite = *p == '\0' && v.size() == columns;
    for (double x : v) finite = finite && std::isfinite(x);
    if (!finite) {
      why = file.string() + ": line " + std::to_string(number) + " is not " +
            std::to_string(columns) + " finite numbers";
      return {};
    }
    ExcitationSample s{};
    s.time = v[0];
    for (int i = 0; i < drives; ++i) {
      s.q[i] = v[static_cast<std::size_t>(1 + i)];
      s.applied[i] = v[static_cast<std::size_t>(1 + drives + i)];
    }
    s.cycle = static_cast<std::uint64_t>(v[columns - 3]);
    s.excitation_period = static_cast<std::uint32_t>(v[columns - 2]);
    s.assembly_mode = static_cast<std::int32_t>(v[columns - 1]);
    samples.push_back(s);
  }
  if (samples.empty()) why = file.string() + ": no samples";
  return samples;
}

}  // namespace nacelle::identify
