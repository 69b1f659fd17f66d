// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt --robot dextar as a user runs it: a real process at 1 kHz, real clients.
#include <gtest/gtest.h>

#include <cmath>

#include "integration/rt_process.hpp"
#include "link/command_names.hpp"
#include "support/commands.hpp"
#include "telemetry/dextar_channels.hpp"
#include "telemetry/telemetry_channels.hpp"

namespace nacelle::testing {
namespace {

using link::CommandType;
using link::MachineState;
using namespace std::chrono_literals;

link::Command moveTo(double x, double y, double duration) {
  return testing::moveTo(x, y, 0.0, duration, 2);  // quintic
}

struct CrossingSeen {
  std::uint64_t samples = 0, gaps = 0;
  int mode_changes = 0;
  double max_joint_error = 0.0, min_abs_delta = 1.0, max_sigma = 0.0;
  double min_y = 1.0;
};

/// Reads telemetry at 60 Hz while heartbeating, until the machine is back in `Enabled`.
CrossingSeen watch(link::LinkClient& client, link::TelemetryReader& reader) {
  CrossingSeen seen;
  const telemetry::ChannelReader<telemetry::DextarRecord> record(client.channels());
  link::TelemetrySample sample;
  std::uint64_t previous = 0;
  int mode = 0;
  bool saw_moving = false;
  const auto end = std::chrono::steady_clock::now() + 8s;
  while (std::chrono::steady_clock::now() < end) {
    while (reader.next(sample)) {
      if (seen.samples > 0 && sample.cycle != previous + 1) ++seen.gaps;
      previous = sample.cycle;
      const telemetry::DextarRecord s = record.read(sample);
      ++seen.samples;
      if (mode != 0 && s.assembly_mode != mode) ++seen.mode_changes;
      mode = s.assembly_mode;
      seen.max_joint_error =
          std::max({seen.max_joint_error, std::abs(s.joint_error[0]), std::abs(s.joint_error[1])});
      seen.min_abs_delta = std::min(seen.min_abs_delta, std::abs(s.delta));
      seen.max_sigma = std::max(seen.max_sigma, s.sigma);
      seen.min_y = std::min(seen.min_y, s.x[1]);
      saw_moving = saw_moving || sample.state == static_cast<std::uint32_t>(MachineState::kMoving);
    }
    client.heartbeat();
    if (saw_moving && client.status().state == MachineState::kEnabled) break;
    std::this_thread::sleep_for(16ms);
  }
  return seen;
}

TEST(DextarRt, CrossingPresetCrossesTwiceAndReturnsWithoutGaps) {
  RtProcess rt(uniqueName("dextar"), {"--robot", "dextar"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  EXPECT_EQ(client.robotName(), "dextar");
  EXPECT_EQ(client.header().period_ns, 1000000);
  ASSERT_EQ(client.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  link::TelemetryReader reader = client.telemetry(true);
  const link::Reply reply = client.request(link::presetCommand("dextar-crossing"), 2000ms);
  ASSERT_EQ(reply.status, link::ReplyStatus::kAccepted) << reply.text;
  const CrossingSeen seen = watch(client, reader);
  EXPECT_EQ(seen.gaps, 0u);
  EXPECT_EQ(reader.missed(), 0u);
  EXPECT_EQ(seen.mode_changes, 2);
  EXPECT_LT(seen.min_abs_delta, 0.01);
  EXPECT_EQ(seen.max_sigma, 1.0);
  EXPECT_LT(seen.min_y, 0.025);  // it went down to Pf = (0, 0.02)
  EXPECT_LT(seen.max_joint_error * 180.0 / std::numbers::pi, 2.0);
  const link::Status st = client.status();
  EXPECT_EQ(st.state, MachineState::kEnabled) << st.fault;
  EXPECT_EQ(st.last_motion_result, 1u);
  EXPECT_EQ(client.latestValue("assembly_mode"), 1.0);
  EXPECT_NEAR(st.pose[1], 0.15, 1e-3);
  EXPECT_EQ(rt.stop(), 0) << rt.log();
}

TEST(DextarRt, MovesAndJogsStayOutOfTheSingularZoneAndBadCommandsAreRejected) {
  RtProcess rt(uniqueName("dextar-bad"), {"--robot", "dextar"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  client.request(command(CommandType::kEnable));
  // Through the singular curve: refused, the reason names the zone.
  const link::Reply through = client.request(moveTo(0.0, 0.05, 1.0), 2000ms);
  EXPECT_EQ(through.reason, link::RejectReason::kUnreachable) << through.text;
  EXPECT_NE(std::string(through.text).find("singular zone"), std::string::npos) << through.text;
  const link::Reply far = client.request(moveTo(0.0, 0.3, 1.0));
  EXPECT_EQ(far.reason, link::RejectReason::kUnreachable) << far.text;
  EXPECT_EQ(client.request(moveTo(std::nan(""), 0.1, 1.0)).reason, link::RejectReason::kNotFinite);
  const link::Reply fast = client.request(moveTo(0.02, 0.13, 0.02), 2000ms);
  EXPECT_EQ(fast.reason, link::RejectReason::kLimit) << fast.text;
  link::Command theta = moveTo(0.0, 0.14, 1.0);
  theta.pose[2] = 0.5;
  EXPECT_EQ(client.request(theta).reason, link::RejectReason::kOutOfRange);
  EXPECT_EQ(client.request(link::settingsCommand({{"eta1", 9.0}, {"eta2", 0.0}})).reason,
            link::RejectReason::kOutOfRange);
  // αε = 1.2: no room left outside the zone.
  EXPECT_EQ(client.request(link::settingsCommand({{"epsilon", 0.3}, {"alpha", 4.0}})).reason,
            link::RejectReason::kOutOfRange);
  EXPECT_EQ(client.request(link::settingsCommand({{"strategy", 1}})).reason,
            link::RejectReason::kUnsupported);
  EXPECT_EQ(client.request(link::settingsCommand({{"eta1", -2.0}, {"eta2", 2.0}})).status,
            link::ReplyStatus::kAccepted);
  EXPECT_EQ(client.latestValue("eta1"), -2.0);

  // A jog down towards the singular curve stops by itself before the zone.
  link::Command jog = command(CommandType::kJog);
  jog.axis = 1;
  jog.velocity = -0.1;
  ASSERT_EQ(client.request(jog).status, link::ReplyStatus::kAccepted);
  for (int i = 0; i < 50 && client.status().state != MachineState::kMoving; ++i)
    std::this_thread::sleep_for(2ms);
  for (int i = 0; i < 100 && client.status().state != MachineState::kEnabled; ++i) {
    client.request(jog);  // keep the dead-man refreshed, as a held key does
    std::this_thread::sleep_for(20ms);
  }
  const link::Status st = client.status();
  EXPECT_EQ(st.state, MachineState::kEnabled) << st.fault;
  EXPECT_GT(st.pose[1], 0.09) << "the jog must stop before the zone around y = 0.0845";
  EXPECT_LT(st.pose[1], 0.12) << "it did move down";
  // Further down is refused up front, with the reason.
  const link::Reply refused = client.request(jog);
  EXPECT_EQ(refused.reason, link::RejectReason::kUnreachable) << refused.text;
  EXPECT_NE(std::string(refused.text).find("singular zone"), std::string::npos) << refused.text;
  EXPECT_TRUE(client.rtAlive());
  EXPECT_EQ(rt.stop(), 0) << rt.log();
}

}  // namespace
}  // namespace nacelle::testing
