// SPDX-License-Identifier: GPL-3.0-or-later
// An identification excitation as nacelle-rt runs it (kExcitationSeries, kExcite): checked
// before it moves, run in the cycle along its Fourier series, its periods counted in the
// telemetry, back at rest at its start; refused with the reason for every bad request, a
// client's series never mixed with another's, stopped by an abort like any motion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "link/link_client.hpp"
#include "rt/machine_rig.hpp"
#include "trajectory/excitation.hpp"

namespace nacelle::testing {
namespace {

using link::CommandType;
using link::MachineState;
using link::RejectReason;
using link::ReplyStatus;

/// Two harmonics a coordinate, at rest at t = 0: a = (A, −A), b = (B, −B/2).
struct Series {
  double a[3][2], b[3][2];
};

Series gentle(double scale = 1.0) {
  Series s{};
  const double amplitude[3] = {0.03 * scale, 0.02 * scale, 0.1 * scale};  // m/s, m/s, rad/s
  for (int c = 0; c < 3; ++c) {
    s.a[c][0] = amplitude[c];
    s.a[c][1] = -amplitude[c];
    s.b[c][0] = 0.5 * amplitude[c];
    s.b[c][1] = -0.25 * amplitude[c];
  }
  return s;
}

link::Command seriesCommand(const Series& s, int c, int harmonics = 2) {
  link::Command cmd = command(CommandType::kExcitationSeries);
  cmd.axis = c;
  cmd.count = harmonics;
  for (int h = 0; h < 2; ++h) {
    cmd.series[0][h] = s.a[c][h];
    cmd.series[1][h] = s.b[c][h];
  }
  return cmd;
}

link::Command excite(const link::Status& at, double period, int periods, int harmonics = 2) {
  link::Command cmd = command(CommandType::kExcite);
  for (int i = 0; i < 3; ++i) cmd.pose[i] = at.pose[i];
  cmd.duration = period;
  cmd.count = periods;
  cmd.profile = harmonics;
  return cmd;
}

/// The rig enabled at rest at its start pose, every coordinate's series sent.
void prepare(MachineRig& rig, const Series& s) {
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.run(200);
  for (int c = 0; c < 3; ++c)
    ASSERT_EQ(rig.request(seriesCommand(s, c)).status, ReplyStatus::kAccepted);
}

trajectory::CartesianExcitation expected(const Series& s, const link::Status& at, double period,
                                         int periods) {
  trajectory::CartesianExcitation e;
  e.start = archi::Pose(at.pose[0], at.pose[1], at.pose[2]);
  e.period = period;
  e.periods = periods;
  e.a.resize(3, 2);
  e.b.resize(3, 2);
  for (int c = 0; c < 3; ++c)
    for (int h = 0; h < 2; ++h) {
      e.a(c, h) = s.a[c][h];
      e.b(c, h) = s.b[c][h];
    }
  return e;
}

TEST(ArchiExcitation, RunsItsSeriesForEveryPeriodAndEndsAtRestAtItsStart) {
  MachineRig rig(archi::Pose(1.15, -0.55, 0.0));
  const Series s = gentle();
  prepare(rig, s);
  const link::Status start = rig.status();
  const std::uint64_t id = rig.send(excite(start, 1.0, 3));
  const auto r = rig.reply(id);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, ReplyStatus::kAccepted) << r->text;
  const trajectory::CartesianExcitation e = expected(s, start, 1.0, 3);

  link::TelemetryReader telemetry(rig.segment_->telemetry, true);
  std::uint32_t highest_period = 0, first_period = 0;
  double largest_gap = 0.0, furthest = 0.0;
  int counted = 0;
  for (int n = 0; n < 7000 && rig.machine_.state() == MachineState::kMoving; ++n) {
    rig.run();
    link::TelemetrySample sample;
    while (telemetry.next(sample)) {
      if (sample.excitation_period == 0) continue;
      const link::TelemetrySample& t = sample;
      const telemetry::ArchiRecord record = rig.record(sample);
      if (first_period == 0) first_period = t.excitation_period;
      highest_period = std::max(highest_period, t.excitation_period);
      ++counted;
      // The setpoint is the series at the machine's own clock: find it within a cycle.
      double best = 1e9;
      for (int k = -2; k <= 2; ++k) {
        const double time = counted * 5e-4 + k * 5e-4;
        best =
            std::min(best, (e.at(time).pose - archi::Pose(record.x_desired[0], record.x_desired[1],
                                                          record.x_desired[2]))
                               .lpNorm<Eigen::Infinity>());
      }
      largest_gap = std::max(largest_gap, best);
      furthest = std::max(furthest, std::hypot(record.x_desired[0] - start.pose[0],
                                               record.x_desired[1] - start.pose[1]));
    }
  }
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  const link::Status end = rig.status();
  EXPECT_EQ(end.last_motion_id, id);
  EXPECT_EQ(end.last_motion_result, 1u) << "done";
  EXPECT_EQ(first_period, 1u);
  EXPECT_EQ(highest_period, 3u);
  EXPECT_NEAR(counted, 6000, 2) << "three periods of 1 s at 2 kHz";
  EXPECT_LT(largest_gap, 1e-9) << "the setpoint is the series";
  EXPECT_GT(furthest, 5e-3) << "the robot went somewhere";
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(end.pose[i], start.pose[i], 1e-4);
  EXPECT_NEAR(end.pose[2], start.pose[2], 1e-3);
}

TEST(ArchiExcitation, EveryBadRequestIsRefusedWithItsReasonAndNothingMoves) {
  MachineRig rig(archi::Pose(1.15, -0.55, 0.0));
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.run(200);
  const link::Status at = rig.status();
  const Series s = gentle();

  // No series yet.
  link::Reply r = rig.request(excite(at, 1.0, 2));
  EXPECT_EQ(r.reason, RejectReason::kBadState) << r.text;
  EXPECT_NE(std::strstr(r.text, "series"), nullptr) << r.text;
  // Series: a coordinate out of range, too many harmonics, a NaN.
  link::Command bad = seriesCommand(s, 0);
  bad.axis = 3;
  EXPECT_EQ(rig.request(bad).reason, RejectReason::kOutOfRange);
  bad = seriesCommand(s, 0);
  bad.count = 9;
  EXPECT_EQ(rig.request(bad).reason, RejectReason::kOutOfRange);
  bad = seriesCommand(s, 1);
  bad.series[1][1] = std::nan("");
  EXPECT_EQ(rig.request(bad).reason, RejectReason::kNotFinite);
  // Two of three coordinates: still refused.
  rig.request(seriesCommand(s, 0));
  rig.request(seriesCommand(s, 1));
  EXPECT_EQ(rig.request(excite(at, 1.0, 2)).reason, RejectReason::kBadState);
  rig.request(seriesCommand(s, 2));
  // The series sent have 2 harmonics, not 3.
  EXPECT_EQ(rig.request(excite(at, 1.0, 2, 3)).reason, RejectReason::kOutOfRange);
  // Period and periods out of range, a start that is not finite.
  EXPECT_EQ(rig.request(excite(at, 0.1, 2)).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(rig.request(excite(at, 1.0, 0)).reason, RejectReason::kOutOfRange);
  link::Command nan_start = excite(at, 1.0, 2);
  nan_start.pose[1] = std::nan("");
  EXPECT_EQ(rig.request(nan_start).reason, RejectReason::kNotFinite);
  // Not at its start: the approach is the client's move.
  link::Command elsewhere = excite(at, 1.0, 2);
  elsewhere.pose[0] += 0.01;
  r = rig.request(elsewhere);
  EXPECT_EQ(r.reason, RejectReason::kBadState) << r.text;
  EXPECT_NE(std::strstr(r.text, "move there first"), nullptr) << r.text;

  // A series that does not start at rest: its speed would jump at t = 0.
  Series jump = s;
  jump.a[1][1] = 0.0;
  rig.request(seriesCommand(jump, 1));
  r = rig.request(excite(at, 1.0, 2));
  EXPECT_EQ(r.reason, RejectReason::kOutOfRange) << r.text;
  EXPECT_NE(std::strstr(r.text, "rest"), nullptr) << r.text;
  rig.request(seriesCommand(s, 1));

  // Too violent for the drives: refused by the move check before anything moves.
  const Series violent = gentle(40.0);
  for (int c = 0; c < 3; ++c) rig.request(seriesCommand(violent, c));
  r = rig.request(excite(at, 1.0, 2));
  EXPECT_TRUE(r.reason == RejectReason::kLimit || r.reason == RejectReason::kUnreachable) << r.text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  rig.run(50);
  const link::Status still = rig.status();
  EXPECT_NEAR(still.pose[0], at.pose[0], 1e-5);
  EXPECT_NEAR(still.pose[1], at.pose[1], 1e-5);
}

TEST(ArchiExcitation, AnotherClientsSeriesNeverCompleteOnesOwn) {
  MachineRig rig(archi::Pose(1.15, -0.55, 0.0));
  const Series s = gentle();
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.run(200);
  rig.request(seriesCommand(s, 0));
  rig.request(seriesCommand(s, 1));
  // A second client sends the third coordinate: the upload starts afresh, for it.
  link::ClientSlot& other = rig.segment_->clients[1];
  other.pid = ::getpid();
  other.generation = 1;
  other.heartbeat_ns = rig.now_ns_;
  link::Command third = seriesCommand(s, 2);
  third.id = (1ull << 32) | 77;
  other.commands.push(third);
  rig.run(2);
  other.heartbeat_ns = rig.now_ns_;
  const link::Reply r = rig.request(excite(rig.status(), 1.0, 2));
  EXPECT_EQ(r.reason, RejectReason::kBadState) << r.text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
}

TEST(ArchiExcitation, AnAbortStopsItOnItsPathAndTheTelemetrySaysItEnded) {
  MachineRig rig(archi::Pose(1.15, -0.55, 0.0));
  prepare(rig, gentle());
  const std::uint64_t id = rig.send(excite(rig.status(), 1.0, 4));
  ASSERT_EQ(rig.reply(id)->status, ReplyStatus::kAccepted);
  rig.run(1500);
  ASSERT_EQ(rig.machine_.state(), MachineState::kMoving);
  rig.request(command(CommandType::kAbort));
  ASSERT_TRUE(rig.runUntil(MachineState::kEnabled, 4000));
  EXPECT_EQ(rig.status().last_motion_result, 2u) << "stopped";
  link::TelemetryReader telemetry(rig.segment_->telemetry, true);
  rig.run(10);
  link::TelemetrySample t;
  int samples = 0;
  while (telemetry.next(t)) {
    EXPECT_EQ(t.excitation_period, 0u);
    ++samples;
  }
  EXPECT_GT(samples, 0);
}

TEST(DextarExcitation, RunsAndIsRefusedLikeArchis) {
  DextarRig rig;
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, ReplyStatus::kAccepted);
  rig.run(200);
  const link::Status at = rig.status();
  // x and y, two harmonics each, a few mm/s.
  link::Command series = command(CommandType::kExcitationSeries);
  series.count = 2;
  for (int c = 0; c < 2; ++c) {
    series.axis = c;
    series.series[0][0] = 0.02;
    series.series[0][1] = -0.02;
    series.series[1][0] = 0.01;
    series.series[1][1] = -0.005;
    ASSERT_EQ(rig.request(series).status, ReplyStatus::kAccepted);
  }
  link::Command coordinate_three = series;
  coordinate_three.axis = 2;
  EXPECT_EQ(rig.request(coordinate_three).reason, RejectReason::kOutOfRange)
      << "DexTAR has x and y only";
  const std::uint64_t id = rig.send(excite(at, 0.8, 2));
  const auto r = rig.reply(id);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, ReplyStatus::kAccepted) << r->text;
  link::TelemetryReader telemetry(rig.segment_->telemetry, true);
  int counted = 0;
  for (int n = 0; n < 3000 && rig.machine_.state() == MachineState::kMoving; ++n) {
    rig.run();
    link::TelemetrySample t;
    while (telemetry.next(t)) counted += t.excitation_period != 0;
  }
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
  EXPECT_EQ(rig.status().last_motion_result, 1u);
  EXPECT_NEAR(counted, 1600, 2) << "two periods of 0.8 s at 1 kHz";
  EXPECT_NEAR(rig.status().pose[0], at.pose[0], 1e-4);
  EXPECT_NEAR(rig.status().pose[1], at.pose[1], 1e-4);

  // Into the singular zone: refused before it moves.
  for (int c = 0; c < 2; ++c) {
    series.axis = c;
    series.series[0][0] = c == 1 ? 1.0 : 0.0;
    series.series[0][1] = c == 1 ? -1.0 : 0.0;
    series.series[1][0] = 0.0;
    series.series[1][1] = 0.0;
    rig.request(series);
  }
  const link::Reply far = rig.request(excite(rig.status(), 0.8, 2));
  EXPECT_EQ(far.status, ReplyStatus::kRejected) << far.text;
  EXPECT_EQ(rig.machine_.state(), MachineState::kEnabled);
}

}  // namespace
}  // namespace nacelle::testing
