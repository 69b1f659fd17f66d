// SPDX-License-Identifier: GPL-3.0-or-later
// The comparison experiment apart from the machine that hosts it: what it asks its host to do,
// run by run, and what it keeps of each measured run.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "link/channel_list.hpp"
#include "machine/strategy_comparison.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::machine {
namespace {

/// A host that does what it is asked and writes it down.
class RecordingHost final : public StrategyComparison::Host {
 public:
  void selectComparisonStrategy(distribution::Strategy strategy, double blend_time) override {
    calls.push_back("strategy " + std::string(distribution::strategyName(strategy)) +
                    (blend_time > 0.0 ? " blended" : ""));
  }
  int startComparisonMove(int, std::uint64_t, const trajectory::CartesianMove&) override {
    calls.push_back("move");
    return 1;  // an approach, then the measured move
  }
  void returnForComparison(int, std::uint64_t, const archi::Pose&) override {
    calls.push_back("return");
  }
  void comparisonEvent(link::EventLevel, const char* text) override { events.push_back(text); }

  std::vector<std::string> calls, events;
};

/// What a client reads of the comparison's status: its report's values, by the names the
/// machine declares (Segment::report_channels).
telemetry::ComparisonReport readBack(const link::Status& st) {
  link::ChannelTable table;
  telemetry::ChannelDeclaration declaration(table);
  const telemetry::ComparisonReport none{};
  channelsOf(declaration, none);
  declaration.publish();
  return telemetry::ChannelReader<telemetry::ComparisonReport>(link::readChannels(table))
      .read(st.experiment.values);
}

/// The measured move's cycles of one run: forces `force` on every drive.
void measureRun(StrategyComparison& c, double force, int cycles) {
  drives::DriveReadout readout;
  control::ControlOutput out;
  out.applied = archi::DriveVector::Constant(force);
  for (int n = 0; n < cycles; ++n) c.measure(true, 1, readout, out, archi::Pose::Zero());
  c.measure(true, 0, readout, out, archi::Pose::Zero());  // the approach is not measured
}

TEST(StrategyComparison, RunsEachStrategyInTurnBackToTheStartBetweenAndRestoresTheOperatorsOne) {
  RecordingHost host;
  StrategyComparison c;
  const archi::Pose start(1.1, -0.55, 0.5);
  c.start(3, 7, 42, trajectory::archiPaperMove(), start, distribution::Strategy::kMinInfinityNorm);
  ASSERT_TRUE(c.active());
  for (int run = 0; run < 3; ++run) {
    c.advance(host, start);  // starts the run
    EXPECT_EQ(c.measuringRun(), 0u) << "nothing measured before its move runs";
    measureRun(c, 100.0 * (run + 1), 10 + run);
    c.advance(host, start);  // its move ended: back to the start
    c.advance(host, start);  // at the start: the next run, or the end
  }
  EXPECT_FALSE(c.active());
  const std::vector<std::string> expected = {
      "strategy two-arm", "move", "return", "strategy min-2",  "move", "return",
      "strategy min-inf", "move", "return", "strategy min-inf"};
  EXPECT_EQ(host.calls, expected);
  link::Status st{};
  c.fillStatus(st);
  EXPECT_EQ(st.experiment.state, link::ExperimentState::kDone);
  EXPECT_EQ(st.experiment.id, 42u);
  EXPECT_EQ(st.experiment.steps_done, 3u);
  EXPECT_EQ(st.experiment.steps, 3u);
  const telemetry::ComparisonReport report = readBack(st);  // through the wire's names
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(report.runs[k].strategy, static_cast<std::uint32_t>(k));
    EXPECT_EQ(report.runs[k].measured, 1u);
    EXPECT_EQ(report.runs[k].samples, static_cast<std::uint64_t>(10 + k)) << "its own cycles";
    EXPECT_DOUBLE_EQ(report.runs[k].peak_force, 100.0 * (k + 1));
    EXPECT_DOUBLE_EQ(report.runs[k].rms_force, 100.0 * (k + 1));
    EXPECT_DOUBLE_EQ(report.runs[k].peak_force_per_drive[3], 100.0 * (k + 1));
  }
  EXPECT_EQ(report.start[0], 1.1);
  EXPECT_EQ(report.end[2], 0.5);
  ASSERT_FALSE(host.events.empty());
  EXPECT_NE(host.events.back().find("min-inf 300.0 N"), std::string::npos) << host.events.back();
}

TEST(StrategyComparison, AFailureRestoresTheOperatorsStrategyBlendedAndSaysWhy) {
  RecordingHost host;
  StrategyComparison c;
  c.start(0, 1, 5, trajectory::archiPaperMove(), archi::Pose::Zero(),
          distribution::Strategy::kTwoArmLike);
  c.advance(host, archi::Pose::Zero());
  measureRun(c, 50.0, 3);
  EXPECT_EQ(c.measuringRun(), 0u) << "the approach's cycle ended the measuring";
  c.fail(host, "aborted by the operator", archi::Pose(1.0, 0.0, 0.0), 0.05);
  EXPECT_FALSE(c.active());
  EXPECT_EQ(host.calls.back(), "strategy two-arm blended");
  link::Status st{};
  c.fillStatus(st);
  EXPECT_EQ(st.experiment.state, link::ExperimentState::kFailed);
  EXPECT_STREQ(st.experiment.text, "aborted by the operator");
  EXPECT_EQ(readBack(st).end[0], 1.0);
  EXPECT_EQ(readBack(st).runs[0].measured, 0u) << "a run cut short is not a measured run";
  c.fail(host, "again", archi::Pose::Zero(), 0.0);
  EXPECT_EQ(host.calls.size(), 3u) << "failing an ended comparison does nothing";
}

}  // namespace
}  // namespace nacelle::machine
