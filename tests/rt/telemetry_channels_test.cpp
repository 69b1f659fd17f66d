// SPDX-License-Identifier: GPL-3.0-or-later
// The telemetry's self-description: each robot's machine declares its channels in the segment
// and every sample's values are the quantities their names say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <set>

#include "link/channel_list.hpp"
#include "machine/archi_channels.hpp"
#include "machine/dextar_channels.hpp"
#include "machine/telemetry_channels.hpp"
#include "rt/machine_rig.hpp"

namespace nacelle::machine {
namespace {

using link::CommandType;
using testing::command;

/// The newest sample the machine published.
template <class Rig>
link::TelemetrySample newest(const Rig& rig) {
  link::TelemetryReader reader(rig.segment_->telemetry, false);
  link::TelemetrySample s, last;
  while (reader.next(s)) last = s;
  return last;
}

double value(const std::vector<link::ChannelInfo>& table, const link::TelemetrySample& s,
             const char* name) {
  const int i = link::channelIndex(table, name);
  EXPECT_GE(i, 0) << "no channel " << name;
  return i >= 0 ? s.channels[i] : std::nan("");
}

/// Every name once, a word of letters, digits, '_' and '-', every unit an SI one.
void expectAWellFormedTable(const std::vector<link::ChannelInfo>& table, std::uint32_t declared) {
  ASSERT_FALSE(table.empty());
  EXPECT_EQ(table.size(), declared) << "the robot named more channels than the table holds";
  EXPECT_LE(declared, link::kMaxChannels);
  const std::set<std::string> units = {"",      "m",      "m/s", "m/s²", "rad",
                                       "rad/s", "rad/s²", "N",   "N·m"};
  std::set<std::string> names;
  for (const link::ChannelInfo& c : table) {
    const bool word = !c.name.empty() && std::all_of(c.name.begin(), c.name.end(), [](char k) {
      return std::isalnum(static_cast<unsigned char>(k)) || k == '_' || k == '-';
    });
    EXPECT_TRUE(word) << c.name;
    EXPECT_TRUE(names.insert(c.name).second) << c.name << " twice";
    EXPECT_TRUE(units.count(c.unit)) << c.name << " in " << c.unit;
  }
}

TEST(TelemetryChannels, EachRobotDeclaresEveryChannelOnceWithItsUnit) {
  {
    const testing::MachineRig rig;
    link::ChannelTable dry_run;
    ChannelDeclaration count(dry_run);
    archiChannels(count, link::TelemetrySample{});
    expectAWellFormedTable(link::readChannels(rig.segment_->channels), count.declared());
  }
  {
    const testing::DextarRig rig;
    link::ChannelTable dry_run;
    ChannelDeclaration count(dry_run);
    dextarChannels(count, link::TelemetrySample{});
    expectAWellFormedTable(link::readChannels(rig.segment_->channels), count.declared());
  }
}

TEST(TelemetryChannels, ArchisSampleHoldsUnderEachNameTheQuantityItSays) {
  testing::MachineRig rig;
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(link::MachineState::kEnabled, 2000));
  ASSERT_EQ(rig.request(testing::moveTo(0.9, -0.45, 1.5, 0.5)).status,
            link::ReplyStatus::kAccepted);
  rig.run(300);  // mid-move: every quantity away from 0
  const link::TelemetrySample s = newest(rig);
  const std::vector<link::ChannelInfo> table = link::readChannels(rig.segment_->channels);
  ASSERT_EQ(s.state, static_cast<std::uint32_t>(link::MachineState::kMoving));
  ASSERT_NE(s.applied[2], 0.0);
  EXPECT_EQ(value(table, s, "F3"), s.applied[2]);
  EXPECT_EQ(value(table, s, "q4"), s.q[3]);
  EXPECT_EQ(value(table, s, "qdot1"), s.q_dot[0]);
  EXPECT_EQ(value(table, s, "error_theta"), s.error[2]);
  EXPECT_EQ(value(table, s, "velocity_y"), s.x_dot[1]);
  EXPECT_EQ(value(table, s, "wrench_mz"), s.wrench[2]);
  EXPECT_EQ(value(table, s, "null2"), s.strategy_null[s.strategy % 3][1]);
  EXPECT_EQ(value(table, s, "F_min-inf_4"), s.strategy_forces[2][3]);
  EXPECT_EQ(value(table, s, "lambda_two-arm"), s.strategy_lambda[0]);
  EXPECT_EQ(value(table, s, "strategy"), static_cast<double>(s.strategy));
  EXPECT_EQ(link::channelIndex(table, "torque1"), -1) << "DexTAR's channel is not ARCHI's";
}

TEST(TelemetryChannels, DextarsSampleHoldsUnderEachNameTheQuantityItSays) {
  testing::DextarRig rig;
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(link::MachineState::kEnabled, 2000));
  const link::Reply move = rig.request(testing::moveTo(0.03, 0.14, 0.0, 0.5, 2));
  ASSERT_EQ(move.status, link::ReplyStatus::kAccepted) << move.text;
  rig.run(200);
  const link::TelemetrySample s = newest(rig);
  const std::vector<link::ChannelInfo> table = link::readChannels(rig.segment_->channels);
  ASSERT_EQ(s.state, static_cast<std::uint32_t>(link::MachineState::kMoving));
  ASSERT_NE(s.applied[1], 0.0);
  EXPECT_EQ(value(table, s, "torque2"), s.applied[1]);
  EXPECT_EQ(value(table, s, "torque_asked1"), s.torque[0]);
  EXPECT_EQ(value(table, s, "q2"), s.q[1]);
  EXPECT_EQ(value(table, s, "joint_error1"), s.joint_error[0]);
  EXPECT_EQ(value(table, s, "delta"), s.delta);
  EXPECT_EQ(value(table, s, "sigma"), s.sigma);
  ASSERT_EQ(s.x_true_known, 1u) << "a simulated robot knows its truth";
  EXPECT_EQ(value(table, s, "true_y"), s.x_true[1]);
  EXPECT_EQ(link::channelIndex(table, "q3"), -1) << "two motors, two angles";
  EXPECT_EQ(table[static_cast<std::size_t>(link::channelIndex(table, "torque1"))].unit, "N·m");
}

TEST(TelemetryChannels, AScribbledTableReadsAsPrintableTextEndedWithinItsArrays) {
  testing::MachineRig rig;
  link::Channel& c = rig.segment_->channels.channels[0];
  std::memset(c.name, 0x1b, sizeof c.name);  // escapes, and no end
  c.unit[0] = '\x9b';
  rig.segment_->channels.count.store(1000);  // more than there can be
  const std::vector<link::ChannelInfo> table = link::readChannels(rig.segment_->channels);
  ASSERT_EQ(table.size(), link::kMaxChannels);
  EXPECT_EQ(table[0].name, std::string(link::kChannelNameSize - 1, '?'));
  EXPECT_EQ(table[0].unit.find('\x9b'), std::string::npos);
}

}  // namespace
}  // namespace nacelle::machine
