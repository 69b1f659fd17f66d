// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/move_csv.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "distribution/force_distribution.hpp"

namespace nacelle::sim {

void writeMoveCsv(const std::filesystem::path& file, const experiment::MoveRun& run) {
  const std::unique_ptr<FILE, int (*)(FILE*)> out(std::fopen(file.c_str(), "w"), &std::fclose);
  if (!out) throw std::runtime_error(file.string() + ": cannot create the file");
  std::string header =
      "time,x_d,y_d,theta_d,x,y,theta,x_true,y_true,theta_true,error_x,error_y,error_theta,"
      "vx,vy,vtheta,ax,ay,atheta";
  for (int i = 1; i <= 4; ++i) header += ",F" + std::to_string(i);
  for (const distribution::Strategy s : distribution::kAllStrategies)
    for (int i = 1; i <= 4; ++i)
      header += ",F" + std::to_string(i) + "_" + std::string(distribution::strategyName(s));
  for (int i = 1; i <= 4; ++i) header += ",null" + std::to_string(i);
  header += ",lambda";
  for (int i = 1; i <= 4; ++i) header += ",qdot" + std::to_string(i);
  std::fprintf(out.get(), "%s\n", header.c_str());

  for (const experiment::MoveSample& s : run.samples) {
    std::fprintf(out.get(), "%.6f", s.time);
    const auto put = [&](const auto& v) {
      for (Eigen::Index i = 0; i < v.size(); ++i) std::fprintf(out.get(), ",%.9g", v[i]);
    };
    put(s.desired);
    put(s.estimate);
    put(s.actual);
    put(s.error);
    put(s.velocity);
    put(s.acceleration);
    put(s.applied);
    for (const auto& f : s.strategy_forces) put(f);
    put(s.null_projection);
    std::fprintf(out.get(), ",%.9g", s.lambda);
    put(s.drive_speed);
    std::fputc('\n', out.get());
  }
  if (std::ferror(out.get()) || std::fflush(out.get()) != 0)
    throw std::runtime_error(file.string() + ": write failed (disk full?)");
}

}  // namespace nacelle::sim
