// SPDX-License-Identifier: GPL-3.0-or-later
#include "machine/strategy_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "telemetry/telemetry_channels.hpp"
#include "units/angles.hpp"

namespace nacelle::machine {

void StrategyComparison::start(int client, std::uint32_t generation, std::uint64_t id,
                               const trajectory::CartesianMove& move, const archi::Pose& start,
                               distribution::Strategy original) {
  *this = StrategyComparison{};
  active_ = true;
  client_ = client;
  generation_ = generation;
  id_ = id;
  move_ = move;
  start_ = start;
  for (int i = 0; i < 3; ++i) report_.start[i] = start[i];
  original_ = original;
  state_ = link::ExperimentState::kRunning;
}

void StrategyComparison::advance(Host& host, const archi::Pose& hold) {
  if (!active_) return;
  char text[128];
  switch (phase_) {
    case 0: {  // start run run_ with its strategy
      const auto strategy = static_cast<distribution::Strategy>(run_);
      host.selectComparisonStrategy(strategy, 0.0);  // at rest: no blend needed
      telemetry::ComparisonRun& r = report_.runs[run_];
      r = telemetry::ComparisonRun{};
      r.strategy = static_cast<std::uint32_t>(run_);
      forces_ = distribution::ForceFigures<4>{};
      phase_ = 1;
      std::snprintf(text, sizeof text, "comparison: run %d of 3 (%s)", run_ + 1,
                    distribution::strategyName(strategy).data());
      host.comparisonEvent(link::EventLevel::kInfo, text);
      measure_index_ = host.startComparisonMove(client_, id_, move_);
      return;
    }
    case 1: {  // the measured move ended: keep its figures, go back to the start
      telemetry::ComparisonRun& r = report_.runs[run_];
      r.measured = 1;
      r.rms_force = forces_.rms();
      runs_done_ = run_ + 1;
      phase_ = 2;
      host.returnForComparison(client_, id_, start_);
      return;
    }
    default:  // back at the start
      if (++run_ < distribution::kStrategyCount) {
        phase_ = 0;
        return;
      }
      host.selectComparisonStrategy(original_, 0.0);
      for (int i = 0; i < 3; ++i) report_.end[i] = hold[i];
      state_ = link::ExperimentState::kDone;
      active_ = false;
      std::snprintf(text, sizeof text,
                    "comparison done: peak |F| two-arm %.1f N, min-2 %.1f N, min-inf %.1f N",
                    report_.runs[0].peak_force, report_.runs[1].peak_force,
                    report_.runs[2].peak_force);
      host.comparisonEvent(link::EventLevel::kInfo, text);
  }
}

void StrategyComparison::measure(bool trajectory, int piece, const drives::DriveReadout& readout,
                                 const control::ControlOutput& out,
                                 const archi::Pose& acceleration) {
  measuring_ = active_ && phase_ == 1 && trajectory && piece == measure_index_;
  if (!measuring_) return;
  constexpr double kGravity = 9.80665;
  telemetry::ComparisonRun& r = report_.runs[run_];
  forces_.add(out.applied);
  r.samples = static_cast<std::uint64_t>(forces_.samples());
  r.peak_force = forces_.peak();
  for (int i = 0; i < 4; ++i) {
    r.peak_force_per_drive[i] = forces_.peakPerDrive()[i];
    r.peak_drive_speed = std::max(r.peak_drive_speed, std::abs(readout.velocity[i]));
  }
  r.max_error_xy_mm = std::max(r.max_error_xy_mm, 1e3 * out.error.head<2>().cwiseAbs().maxCoeff());
  r.max_error_theta_deg = std::max(r.max_error_theta_deg, units::degrees(std::abs(out.error.z())));
  r.peak_speed = std::max(r.peak_speed, out.velocity.head<2>().norm());
  r.peak_accel_g = std::max(r.peak_accel_g, acceleration.head<2>().norm() / kGravity);
  r.peak_null_projection = std::max(r.peak_null_projection, std::abs(out.applied_lambda));
}

void StrategyComparison::fail(Host& host, const char* why, const archi::Pose& hold,
                              double blend_time) {
  if (!active_) return;
  active_ = false;
  measuring_ = false;
  state_ = link::ExperimentState::kFailed;
  for (int i = 0; i < 3; ++i) report_.end[i] = hold[i];
  std::snprintf(text_, sizeof text_, "%s", why);
  host.selectComparisonStrategy(original_, blend_time);
  char text[link::kTextSize + 32];
  std::snprintf(text, sizeof text, "comparison stopped: %s", why);
  host.comparisonEvent(link::EventLevel::kWarning, text);
}

void StrategyComparison::fillStatus(link::Status& st) const {
  link::ExperimentReport& e = st.experiment;
  e.id = id_;
  e.state = state_;
  e.steps_done = static_cast<std::uint32_t>(runs_done_);
  e.steps = distribution::kStrategyCount;
  // The report changes only while it runs: once written after its end, the status block keeps
  // it (the machine writes the same block every cycle), and the idle cycle copies nothing.
  if (active_ || !published_) {
    std::snprintf(e.text, sizeof e.text, "%s", text_);
    telemetry::ChannelValues values(e.values);
    channelsOf(values, report_);
    published_ = !active_;
  }
}

}  // namespace nacelle::machine
