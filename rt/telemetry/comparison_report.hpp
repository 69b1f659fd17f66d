// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What ARCHI's strategy comparison measured (rt/machine/strategy_comparison): the paper's
// table, a run per strategy, and the poses before and after. Published as the values of the
// segment's report table (Status::experiment), named like telemetry channels: a client reads
// it back with ChannelReader<ComparisonReport>.

#include <concepts>
#include <cstdint>
#include <type_traits>

#include "link/channel_table.hpp"

namespace nacelle::telemetry {

/// What one strategy did on the measured move of a comparison run.
struct ComparisonRun {
  std::uint32_t strategy = 0;
  std::uint32_t measured = 0;  ///< 1 once the run's move has ended
  std::uint64_t samples = 0;
  double peak_force = 0.0;              ///< max |F| over drives and the move (N)
  double peak_force_per_drive[4] = {};  ///< N
  double rms_force = 0.0;               ///< over drives and the move (N)
  double max_error_xy_mm = 0.0, max_error_theta_deg = 0.0;
  double peak_speed = 0.0;            ///< max ‖(ẋ, ẏ)‖ of the estimate (m/s)
  double peak_accel_g = 0.0;          ///< max ‖(ẍ, ÿ)‖ of the filtered estimate / g
  double peak_drive_speed = 0.0;      ///< max |q̇| measured (m/s)
  double peak_null_projection = 0.0;  ///< max |λ| of the applied forces (N)
};

struct ComparisonReport {
  ComparisonRun runs[3];              ///< by Strategy
  double start[3] = {}, end[3] = {};  ///< poses before and after (m, m, rad)
};

namespace detail {
/// One run's figures under its strategy's names ("min-2_peak"): literal names, so that
/// writing the values each cycle formats nothing.
template <class Sink, class Run>
void runChannels(Sink& c, Run& r, const char* const (&name)[15]) {
  using K = link::ChannelKind;
  c(name[0], "", K::kDiagnostic, r.strategy);
  c(name[1], "", K::kDiagnostic, r.measured);
  c(name[2], "", K::kDiagnostic, r.samples);
  c(name[3], "N", K::kCommanded, r.peak_force);
  c(name[4], "N", K::kCommanded, r.peak_force_per_drive[0]);
  c(name[5], "N", K::kCommanded, r.peak_force_per_drive[1]);
  c(name[6], "N", K::kCommanded, r.peak_force_per_drive[2]);
  c(name[7], "N", K::kCommanded, r.peak_force_per_drive[3]);
  c(name[8], "N", K::kCommanded, r.rms_force);
  c(name[9], "mm", K::kEstimated, r.max_error_xy_mm);
  c(name[10], "deg", K::kEstimated, r.max_error_theta_deg);
  c(name[11], "m/s", K::kEstimated, r.peak_speed);
  c(name[12], "g", K::kEstimated, r.peak_accel_g);
  c(name[13], "m/s", K::kMeasured, r.peak_drive_speed);
  c(name[14], "N", K::kCommanded, r.peak_null_projection);
}

#define NACELLE_COMPARISON_RUN_NAMES(S)                                                        \
  {                                                                                            \
    S "_strategy", S "_measured", S "_samples", S "_peak", S "_peak1", S "_peak2", S "_peak3", \
        S "_peak4", S "_rms", S "_error_xy", S "_error_theta", S "_speed", S "_accel",         \
        S "_drive_speed", S "_null"                                                            \
  }
inline constexpr const char* kRunNames[3][15] = {NACELLE_COMPARISON_RUN_NAMES("two-arm"),
                                                 NACELLE_COMPARISON_RUN_NAMES("min-2"),
                                                 NACELLE_COMPARISON_RUN_NAMES("min-inf")};
#undef NACELLE_COMPARISON_RUN_NAMES
}  // namespace detail

template <class Sink, class Report>
requires std::same_as<std::remove_const_t<Report>, ComparisonReport>
void channelsOf(Sink& c, Report& s) {
  using K = link::ChannelKind;
  for (int k = 0; k < 3; ++k) detail::runChannels(c, s.runs[k], detail::kRunNames[k]);
  c("start_x", "m", K::kEstimated, s.start[0]);
  c("start_y", "m", K::kEstimated, s.start[1]);
  c("start_theta", "rad", K::kEstimated, s.start[2]);
  c("end_x", "m", K::kEstimated, s.end[0]);
  c("end_y", "m", K::kEstimated, s.end[1]);
  c("end_theta", "rad", K::kEstimated, s.end[2]);
}

}  // namespace nacelle::telemetry
