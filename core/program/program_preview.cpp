// SPDX-License-Identifier: GPL-3.0-or-later
#include "program/program_preview.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "robots/friction.hpp"

namespace nacelle::program {
namespace {

using distribution::Strategy;

int index(Strategy s) {
  return static_cast<int>(s);
}

void add(StrategyLoad& load, double time, const archi::DriveVector& forces) {
  load.figures.add(forces, time);
}

void finish(StrategyLoad& load, double limit) {
  load.peak_force = load.figures.peak();
  load.peak_time = load.figures.peakTime();
  load.peak_drive = load.figures.peakDrive();
  load.rms_force = load.figures.rms();
  load.margin = limit - load.peak_force;
  load.within = load.peak_force <= limit;
}

void merge(StrategyLoad& into, const StrategyLoad& step) {
  into.figures.merge(step.figures);
}

class Previewer {
 public:
  Previewer(const archi::ArchiDynamics& dynamics, const PreviewOptions& options)
      : dynamics_(dynamics),
        options_(options),
        two_arm_(options.preload),
        strategies_{&two_arm_, &min2_, &min_inf_},
        workspace_(dynamics.kinematics().model()) {}

  /// The predicted forces of every strategy at one planned sample; false and `problem` set if
  /// the sample breaks a limit for the strategy that runs it.
  bool sample(const trajectory::CartesianSetpoint& sp, Strategy runs_with,
              std::array<archi::DriveVector, 3>& forces, std::string& problem) const {
    const archi::ArchiModel& model = dynamics_.kinematics().model();
    const archi::PoseVerdict verdict = workspace_.check(sp.pose, options_.check.stroke_margin);
    if (!verdict.ok()) {
      char why[160];
      archi::describe(verdict, why, sizeof why);
      problem = why;
      return false;
    }
    const archi::JacobianParts parts = dynamics_.kinematics().jacobianParts(sp.pose);
    const archi::DriveVector speed = parts.jm * sp.velocity;
    archi::DriveVector friction;
    for (int i = 0; i < 4; ++i)
      friction[i] = model.viscous_friction * speed[i] +
                    model.coulomb_friction * friction::smoothSign(speed[i]);
    const archi::Wrench wrench = dynamics_.inverseDynamics(sp.pose, sp.velocity, sp.acceleration) +
                                 parts.jm.transpose() * friction;
    const distribution::DriveStatics statics = distribution::archiStatics(parts);
    distribution::DistributionResult result;
    for (int k = 0; k < 3; ++k) {
      strategies_[static_cast<std::size_t>(k)]->distribute(statics, wrench, result);
      forces[static_cast<std::size_t>(k)] = result.forces;
    }
    char line[160];
    for (int i = 0; i < 4; ++i) {
      const archi::DriveLimits& limits = model.drives[static_cast<std::size_t>(i)];
      const double speed_limit = options_.check.speed_margin * limits.max_speed;
      if (std::abs(speed[i]) > speed_limit) {
        std::snprintf(line, sizeof line, "drive %d needs %.3f m/s, limit %.3f m/s", i + 1,
                      std::abs(speed[i]), speed_limit);
        problem = line;
        return false;
      }
      const double need = std::abs(forces[static_cast<std::size_t>(index(runs_with))][i]);
      const double force_limit = options_.check.force_margin * limits.max_force;
      if (need > force_limit) {
        std::snprintf(line, sizeof line, "drive %d needs %.1f N under %s, limit %.1f N", i + 1,
                      need, std::string(distribution::strategyName(runs_with)).c_str(),
                      force_limit);
        problem = line;
        return false;
      }
    }
    return true;
  }

 private:
  const archi::ArchiDynamics& dynamics_;
  const PreviewOptions& options_;
  distribution::TwoArmLike two_arm_;
  distribution::MinEuclideanNorm min2_;
  distribution::MinInfinityNorm min_inf_;
  std::array<const distribution::ForceDistribution*, 3> strategies_;
  archi::ArchiWorkspace workspace_;
};

}  // namespace

ProgramPreview previewArchiProgram(const Program& program, const archi::ArchiDynamics& dynamics,
                                   const archi::Pose& start, const PreviewOptions& options) {
  ProgramPreview preview;
  const archi::ArchiModel& model = dynamics.kinematics().model();
  preview.force_limit =
      options.force_limit > 0.0 ? options.force_limit : archi::maxDriveForce(model);
  const Previewer previewer(dynamics, options);

  {
    const archi::PoseVerdict v =
        archi::ArchiWorkspace(model).check(start, options.check.stroke_margin);
    if (!v.ok()) {
      char why[160];
      archi::describe(v, why, sizeof why);
      preview.ok = false;
      preview.problem = std::string("the start pose: ") + why;
      return preview;
    }
  }
  archi::Pose at = start;
  Strategy strategy = options.initial_strategy;
  std::array<archi::DriveVector, 3> forces;
  // The same pass again, from the same pose with the same strategy: same loads and the same
  // verdict.
  const auto repeats_first = [&](int) {
    return (at - start).norm() < 1e-12 && strategy == options.initial_strategy;
  };
  walkProgram(
      program, preview, repeats_first, [&](const Step& step, StepPreview& sp, const auto& refuse) {
        sp.from = at;
        sp.runs_with = strategy;
        switch (step.kind) {
          case StepKind::kStrategy:
            strategy = step.strategy;
            sp.runs_with = strategy;
            break;
          case StepKind::kCrossing:
            refuse(sp.start, "a DexTAR step in an ARCHI program");
            break;
          case StepKind::kDwell: {
            sp.duration = step.duration;
            // At rest: what holding the pose needs (nothing but the preload's share).
            trajectory::CartesianSetpoint rest;
            rest.pose = at;
            std::string problem;
            if (!previewer.sample(rest, strategy, forces, problem)) {
              refuse(sp.start, problem);
              break;
            }
            for (int s = 0; s < 3; ++s)
              add(sp.load[static_cast<std::size_t>(s)], sp.start,
                  forces[static_cast<std::size_t>(s)]);
            break;
          }
          case StepKind::kMove: {
            const trajectory::CartesianMove move(
                at, step.pose, trajectory::MotionProfile(step.profile, step.duration));
            sp.duration = step.duration;
            const double wanted = std::ceil(step.duration / options.check.sample_period);
            const int samples =
                static_cast<int>(std::clamp(wanted, static_cast<double>(options.check.min_samples),
                                            static_cast<double>(options.check.max_samples)));
            // The goal first: a bad goal is reported as such, not as what the path meets on its
            // way there.
            std::string problem;
            if (!previewer.sample(move.at(step.duration), strategy, forces, problem)) {
              refuse(sp.start + step.duration, "the goal: " + problem);
              break;
            }
            for (int n = 0; n <= samples; ++n) {
              const double t = step.duration * n / samples;
              if (!previewer.sample(move.at(t), strategy, forces, problem)) {
                refuse(sp.start + t, problem);
                break;
              }
              for (int s = 0; s < 3; ++s)
                add(sp.load[static_cast<std::size_t>(s)], sp.start + t,
                    forces[static_cast<std::size_t>(s)]);
              if (options.keep_samples) preview.samples.push_back({sp.start + t, forces});
            }
            at = step.pose;
            break;
          }
        }
        if (!preview.ok) return;
        for (int s = 0; s < 3; ++s) {
          finish(sp.load[static_cast<std::size_t>(s)], preview.force_limit);
          merge(preview.total[static_cast<std::size_t>(s)], sp.load[static_cast<std::size_t>(s)]);
        }
      });
  for (int s = 0; s < 3; ++s) {
    StrategyLoad& total = preview.total[static_cast<std::size_t>(s)];
    finish(total, preview.force_limit);
    if (total.within) preview.within_limit.push_back(static_cast<Strategy>(s));
  }
  return preview;
}

}  // namespace nacelle::program
