// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/compare_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "ctl/arguments.hpp"
#include "ctl/link_requests.hpp"
#include "ctl/output.hpp"
#include "distribution/force_distribution.hpp"
#include "link/command_names.hpp"
#include "link/link_client.hpp"
#include "telemetry/comparison_report.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::ctl {
namespace {

using nlohmann::json;

struct CompareOptions {
  std::string preset;  ///< empty: the move given by pose, duration and profile
  std::string pose;
  double duration = 0.0;
  std::string profile = "sine-ramp";
};

/// The comparison's command: a preset, or a move to a pose.
link::Command comparisonCommand(const CompareOptions& o) {
  // The robot knows its presets and says which it has; a name no field can hold is ours.
  if (o.preset.size() >= link::kChannelNameSize)
    throw Usage("--preset: '" + o.preset + "' is longer than any preset's name");
  link::Command c = link::experimentCommand("strategy-comparison", o.preset);
  if (o.preset.empty()) {
    if (o.pose.empty()) throw Usage("compare: give --preset, or --pose and --duration");
    const std::array<double, 3> p = parsePose(o.pose);
    const trajectory::ProfileKind kind = parseProfileArgument(o.profile);
    for (int i = 0; i < 3; ++i) c.pose[i] = p[static_cast<std::size_t>(i)];
    c.duration = o.duration;
    c.profile = static_cast<std::int32_t>(kind);
  }
  return c;
}

/// Heartbeats until comparison `id` has ended (every move of it is ours); its final status.
link::Status followComparison(link::LinkClient& client, std::uint64_t id, bool json_output) {
  link::Status s{};
  std::uint32_t reported = 0;
  while (true) {
    client.heartbeat();
    if (!client.rtAlive()) throw link::LinkError("lost nacelle-rt during the comparison");
    s = client.status();
    if (s.experiment.id == id && s.experiment.steps_done > reported && !json_output) {
      reported = s.experiment.steps_done;
      std::fprintf(stderr, "run %u of 3 done\n", reported);
    }
    if (s.experiment.id == id && (s.experiment.state == link::ExperimentState::kDone ||
                                  s.experiment.state == link::ExperimentState::kFailed))
      return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

json comparisonJson(const link::Status& status, const telemetry::ComparisonReport& s) {
  json strategies = json::object();
  for (const telemetry::ComparisonRun& run : s.runs) {
    strategies[std::string(distribution::strategyName(static_cast<distribution::Strategy>(
        run.strategy)))] = {{"peak_force", run.peak_force},
                            {"peak_force_per_drive",
                             {run.peak_force_per_drive[0], run.peak_force_per_drive[1],
                              run.peak_force_per_drive[2], run.peak_force_per_drive[3]}},
                            {"rms_force", run.rms_force},
                            {"max_error_xy_mm", run.max_error_xy_mm},
                            {"max_error_theta_deg", run.max_error_theta_deg},
                            {"peak_speed", run.peak_speed},
                            {"peak_accel_g", run.peak_accel_g},
                            {"peak_drive_speed", run.peak_drive_speed},
                            {"peak_null_projection", run.peak_null_projection},
                            {"samples", run.samples}};
  }
  const double back = std::hypot(s.end[0] - s.start[0], s.end[1] - s.start[1]);
  return {{"strategies", strategies},
          {"force_limit", status.drive_limit},
          {"start", {s.start[0], s.start[1], s.start[2]}},
          {"end", {s.end[0], s.end[1], s.end[2]}},
          {"returned_to_start", back < 1e-4 && std::abs(s.end[2] - s.start[2]) < 1e-3}};
}

/// The margins are to the drive force limit of the config nacelle-rt runs (Status::drive_limit).
void printComparisonTable(const link::Status& status, const telemetry::ComparisonReport& s) {
  const double force_limit = status.drive_limit;
  const double reference = s.runs[1].peak_force;
  char margin[32];
  std::snprintf(margin, sizeof margin, "margin %.0f", force_limit);
  std::printf("%-9s %10s %8s %9s %9s %9s %11s\n", "strategy", "peak |F|", "vs min-2", "rms F",
              "err xy", "err θ", margin);
  for (const telemetry::ComparisonRun& run : s.runs)
    std::printf(
        "%-9s %8.1f N %+7.1f%% %7.1f N %6.3f mm %6.3f ° %9.1f N\n",
        distribution::strategyName(static_cast<distribution::Strategy>(run.strategy)).data(),
        run.peak_force, 100.0 * (run.peak_force / reference - 1.0), run.rms_force,
        run.max_error_xy_mm, run.max_error_theta_deg, force_limit - run.peak_force);
  trajectory::printArchiPaperPeaks(stdout);
}

int runComparison(const GlobalOptions& g, const CompareOptions& o) {
  link::LinkClient client(g.name);
  const link::Command c = comparisonCommand(o);
  const std::uint64_t id = client.send(c);
  const auto r = client.waitReply(id, std::chrono::milliseconds(2000));
  if (!r) throw link::LinkError("no reply from nacelle-rt");
  if (r->status != link::ReplyStatus::kAccepted) {
    reportRejection(*r);
    return 1;
  }
  const link::Status s = followComparison(client, id, g.json_output);
  if (s.experiment.state == link::ExperimentState::kFailed) {
    std::fprintf(stderr, "nacelle-ctl: comparison failed: %s\n", s.experiment.text);
    return 1;
  }
  // What it measured: the experiment's values, by the names of the segment's report table.
  const telemetry::ComparisonReport report =
      telemetry::ChannelReader<telemetry::ComparisonReport>(client.reportChannels())
          .read(s.experiment.values);
  if (g.json_output)
    std::cout << jsonText(comparisonJson(s, report)) << '\n';
  else
    printComparisonTable(s, report);
  return 0;
}

}  // namespace

void addCompareCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto o = std::make_shared<CompareOptions>();
  CLI::App* compare_command = app.add_subcommand(
      "compare", "Run one move once per strategy, back to the start between runs; print the table");
  compare_command->add_option("--preset", o->preset, "archi-paper or archi-paper-return");
  compare_command->add_option("--pose", o->pose,
                              "Goal X,Y,THETA of the compared move (instead of a preset)");
  compare_command->add_option("--duration", o->duration, "Move time (s) with --pose");
  compare_command->add_option("--profile", o->profile, "sine-ramp, cycloidal or quintic")
      ->default_val("sine-ramp");
  commands.push_back({compare_command, [&global, o] { return runComparison(global, *o); }});
}

}  // namespace nacelle::ctl
