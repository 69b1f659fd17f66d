// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/archi_commands.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "distribution/force_distribution.hpp"
#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "robots/archi/archi_forward_kinematics.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "sim/json_output.hpp"
#include "sim/number_list.hpp"
#include "sim/robot_options.hpp"

namespace nacelle::sim {
namespace {

using nlohmann::json;

archi::ArchiModel loadArchiModel(const RobotOptions& options) {
  return loadArchi(options).model;
}

archi::Pose parsePose(const std::string& text, const std::string& what) {
  const auto v = parseNumberList(text, 3, what);
  return {v[0], v[1], v[2]};
}

/// A pose the machine may be sent to, or a UsageError saying why not.
void requireValidPose(const archi::ArchiModel& model, const archi::Pose& pose) {
  const archi::PoseVerdict verdict = archi::ArchiWorkspace(model).check(pose);
  if (!verdict.ok()) throw UsageError("--pose: " + archi::describe(verdict));
}

void printVector(const char* label, const Eigen::Ref<const Eigen::VectorXd>& v, const char* unit) {
  std::printf("%-10s", label);
  for (Eigen::Index i = 0; i < v.size(); ++i) std::printf(" %12.6f", v[i]);
  std::printf("  %s\n", unit);
}

// ---- kinematics -------------------------------------------------------------------------

struct KinematicsOptions {
  RobotOptions robot;
  std::string pose;
  bool json = false;
};

void runKinematics(const KinematicsOptions& o) {
  const archi::ArchiModel model = loadArchiModel(o.robot);
  const archi::Pose pose = parsePose(o.pose, "--pose");
  requireValidPose(model, pose);
  const archi::ArchiKinematics kinematics(model);
  archi::DriveVector q;
  kinematics.inverse(pose, q);
  const archi::DriveJacobian jm = kinematics.jacobian(pose);
  if (o.json) {
    std::cout << json{{"q", toJson(q)}, {"jm", toJson(jm)}}.dump() << '\n';
    return;
  }
  printVector("q", q, "m");
  std::printf("J_m (q̇ = J_m ẋ; columns x, y, θ)\n");
  for (int r = 0; r < 4; ++r) printVector("", jm.row(r).transpose(), "");
}

// ---- forward ----------------------------------------------------------------------------

struct ForwardOptions {
  RobotOptions robot;
  std::string q;
  std::string guess;
  bool json = false;
};

const char* statusName(archi::ForwardStatus s) {
  switch (s) {
    case archi::ForwardStatus::kConverged:
      return "converged";
    case archi::ForwardStatus::kNoSolution:
      return "no-solution";
    case archi::ForwardStatus::kNotConverged:
      return "not-converged";
  }
  return "unknown";
}

void runForward(const ForwardOptions& o) {
  const archi::ArchiModel model = loadArchiModel(o.robot);
  const auto values = parseNumberList(o.q, 4, "--q");
  const archi::DriveVector q(values[0], values[1], values[2], values[3]);
  std::optional<archi::Pose> guess;
  if (!o.guess.empty()) guess = parsePose(o.guess, "--guess");

  const archi::ArchiForwardKinematics forward(model);
  const archi::ForwardSolution ls = forward.leastSquares(q, guess);
  if (ls.status == archi::ForwardStatus::kNoSolution)
    throw UsageError("--q: no nacelle pose reaches these drive positions");
  // The pose may be one the machine must not be in (outside a stroke, near a singularity).
  const archi::PoseVerdict verdict = archi::ArchiWorkspace(model).check(ls.pose);
  json subsets = json::array();
  for (int omitted = 0; omitted < 4; ++omitted) {
    const archi::ForwardSolution s = forward.subset(q, omitted, ls.pose);
    json entry{{"omitted_drive", omitted + 1}, {"status", statusName(s.status)}};
    if (s.status == archi::ForwardStatus::kConverged) entry["pose"] = toJson(s.pose);
    subsets.push_back(entry);
  }
  if (o.json) {
    std::cout << json{{"pose", toJson(ls.pose)},     {"status", statusName(ls.status)},
                      {"iterations", ls.iterations}, {"residual", ls.residual},
                      {"valid", verdict.ok()},       {"verdict", archi::describe(verdict)},
                      {"subsets", subsets}}
                     .dump()
              << '\n';
    return;
  }
  printVector("pose", ls.pose, "m, m, rad (least squares over 4 drives)");
  std::printf("status %s after %d iterations, residual %.3e m\n", statusName(ls.status),
              ls.iterations, ls.residual);
  std::printf("%s\n", archi::describe(verdict).c_str());
  for (const auto& s : subsets) {
    if (!s.contains("pose")) {
      std::printf("without drive %d: no solution\n", s["omitted_drive"].get<int>());
      continue;
    }
    std::printf("without drive %d: %12.6f %12.6f %12.6f\n", s["omitted_drive"].get<int>(),
                s["pose"][0].get<double>(), s["pose"][1].get<double>(), s["pose"][2].get<double>());
  }
}

// ---- distribute -------------------------------------------------------------------------

struct DistributeOptions {
  RobotOptions robot;
  std::string pose;
  std::string wrench;
  double preload = 0.0;
  bool json = false;
};

void runDistribute(const DistributeOptions& o) {
  const archi::ArchiModel model = loadArchiModel(o.robot);
  const archi::Pose pose = parsePose(o.pose, "--pose");
  requireValidPose(model, pose);
  const auto w = parseNumberList(o.wrench, 3, "--wrench");
  const archi::Wrench wrench(w[0], w[1], w[2]);
  if (!std::isfinite(o.preload)) throw UsageError("--preload: must be a finite number (N)");

  const archi::ArchiKinematics kinematics(model);
  const distribution::DriveStatics statics =
      distribution::archiStatics(kinematics.jacobianParts(pose));
  const distribution::TwoArmLike two_arm(o.preload);
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  const distribution::ForceDistribution* strategies[] = {&two_arm, &min2, &min_inf};

  json out_strategies = json::object();
  if (!o.json)
    std::printf("%-8s %10s %10s %10s %10s %10s %10s %10s\n", "strategy", "F1 N", "F2 N", "F3 N",
                "F4 N", "max|F| N", "|F|2 N", "lambda N");
  for (const auto* strategy : strategies) {
    distribution::DistributionResult r;
    strategy->distribute(statics, wrench, r);
    const std::string name(distribution::strategyName(strategy->strategy()));
    out_strategies[name] = {{"forces", toJson(r.forces)},
                            {"max_abs", r.max_abs},
                            {"norm2", r.norm2},
                            {"lambda", r.lambda},
                            {"null_projection", toJson(r.null_projection)},
                            {"residual", r.residual}};
    if (!o.json)
      std::printf("%-8s %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f\n", name.c_str(),
                  r.forces[0], r.forces[1], r.forces[2], r.forces[3], r.max_abs, r.norm2, r.lambda);
  }
  if (o.json) {
    std::cout << json{{"strategies", out_strategies},
                      {"null_space", toJson(statics.null_direction)}}
                     .dump()
              << '\n';
    return;
  }
  printVector("null space", statics.null_direction, "(unit; + compresses the nacelle)");
}

}  // namespace

void addArchiCommands(CLI::App& app) {
  // The option structs live as long as the app: CLI11 writes into them while parsing.
  auto kin = std::make_shared<KinematicsOptions>();
  CLI::App* k = app.add_subcommand("kinematics", "Drive positions and J_m of a nacelle pose");
  addRobotOptions(*k, kin->robot);
  k->add_option("--pose", kin->pose, "Nacelle pose X,Y,THETA (m, m, rad)")->required();
  k->add_flag("--json", kin->json, "Print one JSON object");
  k->callback([kin] { runKinematics(*kin); });

  auto fwd = std::make_shared<ForwardOptions>();
  CLI::App* f = app.add_subcommand(
      "forward", "Nacelle pose from four drive positions: least squares and each 3-drive subset");
  addRobotOptions(*f, fwd->robot);
  f->add_option("--q", fwd->q, "Drive positions Q1,Q2,Q3,Q4 (m)")->required();
  f->add_option("--guess", fwd->guess, "Starting pose X,Y,THETA for Gauss-Newton");
  f->add_flag("--json", fwd->json, "Print one JSON object");
  f->callback([fwd] { runForward(*fwd); });

  auto dist = std::make_shared<DistributeOptions>();
  CLI::App* d = app.add_subcommand("distribute",
                                   "Drive forces of every strategy for a nacelle wrench at a pose");
  addRobotOptions(*d, dist->robot);
  d->add_option("--pose", dist->pose, "Nacelle pose X,Y,THETA (m, m, rad)")->required();
  d->add_option("--wrench", dist->wrench, "Nacelle wrench FX,FY,MZ (N, N, N·m)")->required();
  d->add_option("--preload", dist->preload, "Two-arm compression preload c (N)")->default_val(0.0);
  d->add_flag("--json", dist->json, "Print one JSON object");
  d->callback([dist] { runDistribute(*dist); });
}

}  // namespace nacelle::sim
