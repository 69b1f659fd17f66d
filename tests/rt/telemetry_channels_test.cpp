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
#include "rt/machine_rig.hpp"
#include "telemetry/archi_channels.hpp"
#include "telemetry/dextar_channels.hpp"
#include "telemetry/telemetry_channels.hpp"

namespace nacelle::telemetry {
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
    const ArchiRecord none{};
    channelsOf(count, none);
    expectAWellFormedTable(link::readChannels(rig.segment_->channels), count.declared());
  }
  {
    const testing::DextarRig rig;
    link::ChannelTable dry_run;
    ChannelDeclaration count(dry_run);
    const DextarRecord none{};
    channelsOf(count, none);
    expectAWellFormedTable(link::readChannels(rig.segment_->channels), count.declared());
  }
}

/// Every channel value of `record`, in its table's order (as ChannelValues writes them).
template <class Record>
std::vector<double> valuesOf(const Record& record) {
  double values[link::kMaxChannels] = {};
  ChannelValues sink(values);
  channelsOf(sink, record);
  return {values, values + link::kMaxChannels};
}

/// Equal value by value, NaN equal to NaN (an unknown truth).
void expectSameValues(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::isnan(a[i]) && std::isnan(b[i]))) {
      EXPECT_EQ(a[i], b[i]) << "channel " << i;
    }
}

/// ARCHI enabled and 0.15 s into a 0.5 s move: every quantity away from 0.
void moveArchi(testing::MachineRig& rig) {
  ASSERT_EQ(rig.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  ASSERT_TRUE(rig.runUntil(link::MachineState::kEnabled, 2000));
  ASSERT_EQ(rig.request(testing::moveTo(0.9, -0.45, 1.5, 0.5)).status,
            link::ReplyStatus::kAccepted);
  rig.run(300);
}

TEST(TelemetryChannels, ArchisSampleHoldsUnderEachNameTheQuantityItSays) {
  testing::MachineRig rig;
  moveArchi(rig);
  const link::TelemetrySample s = newest(rig);
  const ArchiRecord& r = rig.machine_.record();  // what the machine recorded this cycle
  const std::vector<link::ChannelInfo> table = link::readChannels(rig.segment_->channels);
  ASSERT_EQ(s.state, static_cast<std::uint32_t>(link::MachineState::kMoving));
  ASSERT_NE(r.applied[2], 0.0);
  EXPECT_EQ(value(table, s, "F3"), r.applied[2]);
  EXPECT_EQ(value(table, s, "q4"), r.q[3]);
  EXPECT_EQ(value(table, s, "qdot1"), r.q_dot[0]);
  EXPECT_EQ(value(table, s, "error_theta"), r.error[2]);
  EXPECT_EQ(value(table, s, "velocity_y"), r.x_dot[1]);
  EXPECT_EQ(value(table, s, "wrench_mz"), r.wrench[2]);
  EXPECT_EQ(value(table, s, "null2"), r.strategy_null[r.strategy % 3][1]);
  EXPECT_EQ(value(table, s, "F_min-inf_4"), r.strategy_forces[2][3]);
  EXPECT_EQ(value(table, s, "lambda_two-arm"), r.strategy_lambda[0]);
  EXPECT_EQ(value(table, s, "max_min-2"), r.strategy_max_abs[1]);
  EXPECT_EQ(value(table, s, "strategy"), static_cast<double>(r.strategy));
  // And what the status says of the same cycle: the pose is the estimate the channels carry.
  EXPECT_EQ(value(table, s, "pose_x"), rig.status().pose[0]);
  EXPECT_EQ(value(table, s, "pose_theta"), rig.status().pose[2]);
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
  const DextarRecord& r = rig.machine_.record();
  const std::vector<link::ChannelInfo> table = link::readChannels(rig.segment_->channels);
  ASSERT_EQ(s.state, static_cast<std::uint32_t>(link::MachineState::kMoving));
  ASSERT_NE(r.applied[1], 0.0);
  EXPECT_EQ(value(table, s, "torque2"), r.applied[1]);
  EXPECT_EQ(value(table, s, "torque_asked1"), r.torque[0]);
  EXPECT_EQ(value(table, s, "q2"), r.q[1]);
  EXPECT_EQ(value(table, s, "joint_error1"), r.joint_error[0]);
  EXPECT_EQ(value(table, s, "delta"), r.delta);
  EXPECT_EQ(value(table, s, "sigma"), r.sigma);
  ASSERT_TRUE(r.knowsTruth()) << "a simulated robot knows its truth";
  EXPECT_EQ(value(table, s, "true_y"), r.x_true[1]);
  // The plant's own platform, which has moved on by a cycle since.
  EXPECT_NEAR(value(table, s, "true_x"), rig.drives_.plant().state().x.x(), 1e-3);
  EXPECT_EQ(value(table, s, "pose_y"), rig.status().pose[1]);
  EXPECT_EQ(link::channelIndex(table, "q3"), -1) << "two motors, two angles";
  EXPECT_EQ(table[static_cast<std::size_t>(link::channelIndex(table, "torque1"))].unit, "N·m");
}

TEST(TelemetryChannels, AClientReadsTheRobotsRecordBackByNameAsTheMachineRecordedIt) {
  testing::MachineRig archi;
  moveArchi(archi);
  const ChannelReader<ArchiRecord> archi_reader(link::readChannels(archi.segment_->channels));
  const ArchiRecord archi_read = archi_reader.read(newest(archi));
  expectSameValues(valuesOf(archi_read), valuesOf(archi.machine_.record()));
  EXPECT_EQ(archi_read.strategy, archi.machine_.record().strategy);
  EXPECT_NE(archi_read.strategy_forces[0][0], 0.0);

  testing::DextarRig dextar;
  ASSERT_EQ(dextar.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  ASSERT_TRUE(dextar.runUntil(link::MachineState::kEnabled, 2000));
  dextar.run(50);
  const std::vector<link::ChannelInfo> dextar_table = link::readChannels(dextar.segment_->channels);
  const DextarRecord dextar_read = ChannelReader<DextarRecord>(dextar_table).read(newest(dextar));
  expectSameValues(valuesOf(dextar_read), valuesOf(dextar.machine_.record()));
  EXPECT_EQ(dextar_read.assembly_mode, dextar.machine_.record().assembly_mode);
  EXPECT_NE(dextar_read.assembly_mode, 0);

  // Bound to another robot's table, a reader finds only the names they share; the rest read
  // NaN, never another quantity.
  const ChannelReader<ArchiRecord> wrong(dextar_table);
  EXPECT_GT(wrong.bound(), 0);
  EXPECT_LT(wrong.bound(), archi_reader.bound());
  const ArchiRecord mixed = wrong.read(newest(dextar));
  EXPECT_EQ(mixed.q[1], dextar_read.q[1]) << "q2 is a channel of both";
  EXPECT_TRUE(std::isnan(mixed.q[3]));
  EXPECT_TRUE(std::isnan(mixed.strategy_forces[2][3]));
  EXPECT_EQ(mixed.strategy, 0u) << "a count the table lacks reads 0";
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

TEST(TelemetryChannels, AJogSpeedChannelNamesItsJogAxisAndAScribbledKindIsAPlainNumber) {
  using link::ChannelKind;
  const char* names[] = {"jog_x",      "jog_y",      "jog_theta", "jog_drive1",
                         "jog_drive2", "jog_drive3", "jog_drive4"};
  for (int axis = 0; axis < link::kJogAxisCount; ++axis) {
    EXPECT_EQ(link::jogSpeedChannel(axis), names[axis]);
    EXPECT_EQ(link::jogAxisOf({names[axis], "m/s", ChannelKind::kJogSpeed}), axis);
    EXPECT_EQ(link::jogAxisOf({names[axis], "m/s", ChannelKind::kSetting}), -1)
        << "a jog axis by its kind, not by its name alone";
  }
  EXPECT_EQ(link::jogSpeedChannel(7), "");
  EXPECT_EQ(link::jogSpeedChannel(-1), "");
  for (const char* other : {"jog_z", "jog_drive5", "jog_drive0", "x", "jog_x "})
    EXPECT_EQ(link::jogAxisOf({other, "m/s", ChannelKind::kJogSpeed}), -1) << other;

  testing::MachineRig rig;
  rig.segment_->channels.channels[0].kind = ChannelKind::kJogSpeed;
  rig.segment_->channels.channels[1].kind = static_cast<ChannelKind>(8);
  const std::vector<link::ChannelInfo> table = link::readChannels(rig.segment_->channels);
  EXPECT_EQ(table[0].kind, ChannelKind::kJogSpeed);
  EXPECT_EQ(table[1].kind, ChannelKind::kDiagnostic) << "a kind no machine declares";
}

}  // namespace
}  // namespace nacelle::telemetry
