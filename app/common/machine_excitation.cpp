// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/machine_excitation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
    series.preset = static_cast<std::int32_t>(a.cols());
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
  excite.preset = periods;
  excite.profile = static_cast<std::int32_t>(a.cols());
  commands.push_back(excite);
  return commands;
}

std::string recordingGap(const std::vector<link::TelemetrySample>& samples,
                         const std::string& what) {
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k].cycle != samples[k - 1].cycle + 1)
      return what + "'s recording has a gap after cycle " + std::to_string(samples[k - 1].cycle);
  return {};
}

id::ArchiRecording archiRecording(const std::vector<link::TelemetrySample>& samples,
                                  double period) {
  id::ArchiRecording r;
  r.period = period;
  for (const link::TelemetrySample& s : samples) {
    r.time.push_back(static_cast<double>(s.cycle - samples.front().cycle) * period);
    r.position.emplace_back(s.q[0], s.q[1], s.q[2], s.q[3]);
    r.force.emplace_back(s.applied[0], s.applied[1], s.applied[2], s.applied[3]);
  }
  return r;
}

id::FiveBarRecording fiveBarRecording(const std::vector<link::TelemetrySample>& samples,
                                      double period) {
  id::FiveBarRecording r;
  r.period = period;
  r.assembly_mode = samples.empty() ? 1 : samples.front().assembly_mode;
  for (const link::TelemetrySample& s : samples) {
    r.time.push_back(static_cast<double>(s.cycle - samples.front().cycle) * period);
    r.position.emplace_back(s.q[0], s.q[1]);
    r.torque.emplace_back(s.applied[0], s.applied[1]);
  }
  return r;
}

bool saveRecordingCsv(const std::filesystem::path& file,
                      const std::vector<link::TelemetrySample>& samples, int drives) {
  std::ofstream csv(file);
  csv << "time_s";
  for (int i = 1; i <= drives; ++i) csv << ",q" << i;
  for (int i = 1; i <= drives; ++i) csv << ",applied" << i;
  csv << ",cycle,excitation_period\n";
  char number[32];
  for (const link::TelemetrySample& s : samples) {
    std::snprintf(number, sizeof number, "%.6f", s.time);
    csv << number;
    for (int i = 0; i < drives; ++i) {
      std::snprintf(number, sizeof number, ",%.12g", s.q[i]);
      csv << number;
    }
    for (int i = 0; i < drives; ++i) {
      std::snprintf(number, sizeof number, ",%.12g", s.applied[i]);
      csv << number;
    }
    csv << ',' << s.cycle << ',' << s.excitation_period << '\n';
  }
  return static_cast<bool>(csv);
}

}  // namespace nacelle::identify
