// SPDX-License-Identifier: GPL-3.0-or-later
#include "program/dextar_program_preview.hpp"

#include <cmath>
#include <cstdio>

#include "trajectory/crossing_trajectory.hpp"

namespace nacelle::program {
namespace {

/// The crossing's torque by nacelle-rt's own multi-model law (τ*, blended with the general
/// model by σ) along the paper's crossing followed exactly: a copy of the controller fed the
/// setpoint's own joint angles every cycle. What a perfect tracking would ask; the real one
/// adds its feedback (and on a compliant loop, a good deal more where σ fades out).
double predictCrossingTorque(const control::FiveBarController& controller, int mode,
                             int& peak_motor) {
  control::FiveBarController ideal(controller.kinematics().model(), controller.settings());
  ideal.setOverconstraint(controller.overconstraint());
  const trajectory::CrossingTrajectory path =
      trajectory::CrossingTrajectory::paper(controller.kinematics().axisSingularPoint());
  five_bar::Joints q;
  if (!controller.kinematics().inverse(path.at(0.0).position, q) || !ideal.reset(q, mode))
    return std::nan("");
  const double period = 1.0 / controller.settings().rate;
  const int cycles = static_cast<int>(std::lround(path.duration() / period));
  double peak = 0.0;
  for (int n = 0; n <= cycles; ++n) {
    const trajectory::PathPoint p = path.at(n * period);
    if (!controller.kinematics().inverse(p.position, q)) return std::nan("");
    const control::FiveBarControlOutput& out =
        ideal.step(q, control::FiveBarDesired{p.position, p.velocity, p.acceleration});
    if (!out.valid) return std::nan("");
    for (int i = 0; i < 2; ++i)
      if (std::abs(out.torque[i]) > peak) {
        peak = std::abs(out.torque[i]);
        peak_motor = i;
      }
  }
  return peak;
}

}  // namespace

DextarProgramPreview previewDextarProgram(const Program& program,
                                          const control::FiveBarController& controller,
                                          const five_bar::Point& start, int mode,
                                          const trajectory::FiveBarCheckLimits& limits) {
  DextarProgramPreview preview;
  preview.torque_limit = controller.settings().torque_limit;
  five_bar::Point at = start;
  char why[192];
  if (!trajectory::fiveBarPoseAllowed(
          controller.kinematics(), start,
          trajectory::fiveBarMinDelta(controller.kinematics(), start, limits.zone), mode,
          limits.type1_margin, why, sizeof why)) {
    preview.ok = false;
    preview.problem = std::string("the start pose: ") + why;
    return preview;
  }
  // A pass that starts where the first did repeats it: counted, not checked again.
  const auto repeats_first = [&](int pass) { return pass == 2 && (at - start).norm() < 1e-12; };
  walkProgram(program, preview, repeats_first,
              [&](const Step& step, DextarStepPreview& sp, const auto& refuse) {
                sp.from = at;
                sp.to = at;
                switch (step.kind) {
                  case StepKind::kStrategy:
                    refuse(sp.start, "an ARCHI step in a DexTAR program");
                    break;
                  case StepKind::kDwell:
                    sp.duration = step.duration;
                    break;
                  case StepKind::kCrossing:
                    // nacelle-rt would approach P0 by itself; the preview does not guess that path.
                    if ((at - kCrossingStart).norm() > 2e-3) {
                      std::snprintf(why, sizeof why,
                                    "the crossing starts at P0 (%.2f, %.2f) m and the robot is at "
                                    "(%.4f, %.4f) m: move there first",
                                    kCrossingStart.x(), kCrossingStart.y(), at.x(), at.y());
                      refuse(sp.start, why);
                      break;
                    }
                    sp.duration = kCrossingDuration;  // there and back: the same mode at P0
                    sp.peak_torque = predictCrossingTorque(controller, mode, sp.peak_motor);
                    if (!std::isfinite(sp.peak_torque)) {
                      refuse(sp.start, "the crossing has no kinematic solution from here");
                      break;
                    }
                    if (sp.peak_torque > preview.peak_torque) {
                      preview.peak_torque = sp.peak_torque;
                      preview.peak_motor = sp.peak_motor;
                    }
                    at = kCrossingStart;
                    break;
                  case StepKind::kMove: {
                    sp.to = five_bar::Point(step.pose.x(), step.pose.y());
                    sp.duration = step.duration;
                    const trajectory::CartesianMove move(
                        planar::Pose(at.x(), at.y(), 0.0), planar::Pose(sp.to.x(), sp.to.y(), 0.0),
                        trajectory::MotionProfile(step.profile, step.duration));
                    double t = 0.0;
                    if (trajectory::checkFiveBarMove(
                            controller, move, mode, limits, why, sizeof why, &t, &sp.peak_torque,
                            &sp.peak_motor) != trajectory::FiveBarMoveFault::kNone) {
                      refuse(sp.start + t, why);
                      break;
                    }
                    if (sp.peak_torque > preview.peak_torque) {
                      preview.peak_torque = sp.peak_torque;
                      preview.peak_motor = sp.peak_motor;
                    }
                    at = sp.to;
                    break;
                  }
                }
              });
  preview.margin = preview.torque_limit - preview.peak_torque;
  return preview;
}

}  // namespace nacelle::program
