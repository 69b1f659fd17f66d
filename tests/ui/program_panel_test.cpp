// SPDX-License-Identifier: GPL-3.0-or-later
// The console's trajectory programs, offscreen against a real nacelle-rt: open the example and
// see every strategy's predicted forces, refuse a bad edit and a program that leaves the
// workspace, run one to its end, pause mid-step (a stop on the path) and resume to the same
// goal, save and open again.
#include <gtest/gtest.h>

#include <QApplication>
#include <QTableWidget>
#include <QTest>

#include <qcustomplot.h>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "integration/rt_process.hpp"
#include "model/program_runner.hpp"
#include "panels/machine_panel.hpp"
#include "panels/program_panel.hpp"
#include "support/console_fixture.hpp"
#include "support/qt_wait.hpp"
#include "widgets/message_line.hpp"
#include "window/main_window.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;

program::Program parse(const std::string& steps) {
  return config::parseProgram("format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n" + steps,
                              "test.yaml");
}

class ProgramPanelTest : public testing::ConsoleFixture {
 protected:
  void SetUp() override {
    startConsole({}, {1500, 900});
    if (HasFatalFailure()) return;
    panel_ = window_->programPanel();
    ASSERT_NE(panel_, nullptr);
  }

  bool runnerIs(ProgramRunner::State state) { return panel_->runner().state() == state; }

  ProgramPanel* panel_ = nullptr;
};

TEST_F(ProgramPanelTest, TheExampleOpensWithEveryStrategysPredictedForces) {
  ASSERT_TRUE(panel_->open(QString::fromStdString(
      (config::resourceDir() / "programs" / "archi-pick-and-back.yaml").string())))
      << panel_->message().toStdString();
  EXPECT_EQ(panel_->table()->rowCount(), 6);
  EXPECT_TRUE(panel_->preview().ok) << panel_->preview().problem;
  EXPECT_TRUE(panel_->verdict().contains("under 750 N throughout: two-arm, min-2, min-inf"))
      << panel_->verdict().toStdString();
  // The predicted peaks beside each move, "two-arm / min-2 / min-inf".
  const QString peaks = panel_->table()->item(0, 6)->text();
  EXPECT_EQ(peaks.count('/'), 2) << peaks.toStdString();
  EXPECT_TRUE(panel_->table()->item(1, 6)->text().isEmpty()) << "a dwell has no peak";
  auto* plot = panel_->findChild<QCustomPlot*>();
  ASSERT_NE(plot, nullptr);
  EXPECT_GT(plot->graph(2)->dataCount(), 1000) << "min-inf's predicted force over time";
  EXPECT_EQ(plot->graph(3)->data()->at(0)->value, 750.0) << "the limit drawn";
}

TEST_F(ProgramPanelTest, ABadEditIsRefusedAndTheStepKeepsItsValue) {
  panel_->setProgram(parse("  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n"));
  panel_->table()->item(0, 4)->setText("-1");
  EXPECT_TRUE(panel_->message().contains("not changed")) << panel_->message().toStdString();
  EXPECT_EQ(panel_->program().steps[0].duration, 0.8);
  EXPECT_EQ(panel_->table()->item(0, 4)->text(), "0.800") << "the table shows what is kept";
  panel_->table()->item(0, 5)->setText("quintic");
  EXPECT_EQ(panel_->program().steps[0].profile, trajectory::ProfileKind::kQuintic);
  panel_->table()->item(0, 1)->setText("1.25");
  EXPECT_EQ(panel_->program().steps[0].pose.x(), 1.25);
}

TEST_F(ProgramPanelTest, AProgramThatLeavesTheWorkspaceCannotRun) {
  enable();
  panel_->setProgram(
      parse("  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n"
            "  - dwell: 0.2\n"
            "  - move: {pose: [2.5, -0.6, 0.0], duration: 0.8}\n"));
  EXPECT_FALSE(panel_->preview().ok);
  EXPECT_TRUE(panel_->verdict().startsWith("refused: step 3 (move)"))
      << panel_->verdict().toStdString();
  EXPECT_FALSE(panel_->run());
  EXPECT_TRUE(panel_->message().contains("refused before it ran: step 3"));
  waitFor([] { return false; }, 200ms);
  EXPECT_EQ(connection_->status().state, link::MachineState::kEnabled) << "nothing moved";
  EXPECT_EQ(connection_->status().motions_completed, 0u);
}

TEST_F(ProgramPanelTest, ARunGoesToTheEndWithTheStepHighlighted) {
  enable();
  panel_->setProgram(
      parse("  - move: {pose: [1.2, -0.6, 0.3], duration: 0.5}\n"
            "  - dwell: 0.3\n"
            "  - strategy: {name: min-inf}\n"
            "  - move: {pose: [1.1, -0.55, 0.5], duration: 0.4}\n"));
  ASSERT_TRUE(panel_->run()) << panel_->message().toStdString();
  EXPECT_TRUE(waitFor([&] { return panel_->runner().currentStep() == 1; }, 2s))
      << "the dwell comes after the first move";
  EXPECT_TRUE(panel_->table()->item(1, 0)->text().startsWith("▶")) << "the step under way";
  ASSERT_TRUE(waitFor([&] { return runnerIs(ProgramRunner::State::kDone); }, 5s))
      << panel_->runner().message().toStdString();
  const link::Status& s = connection_->status();
  EXPECT_NEAR(s.pose[0], 1.1, 1e-3);
  EXPECT_NEAR(s.pose[2], 0.5, 1e-3);
  EXPECT_EQ(connection_->setting("strategy"), 2.0);
  EXPECT_TRUE(panel_->runner().message().startsWith("done: 4 steps"));
  // Measured beside predicted: the first move's peak drive force, from the telemetry.
  waitFor([] { return false; }, 100ms);
  const double measured = panel_->measuredPeak(0);
  ASSERT_FALSE(panel_->preview().steps.empty());
  // The run's own preview stays beside it (from where the run started), min-2 in use.
  const double predicted = panel_->preview().steps[0].load[1].peak_force;
  EXPECT_NEAR(measured, predicted, 0.1 * predicted + 5.0);
  EXPECT_EQ(panel_->table()->item(0, 7)->text(), QString::number(measured, 'f', 0))
      << "the measured column";
  EXPECT_EQ(panel_->measuredPeak(1), 0.0) << "a dwell measures nothing";
}

TEST_F(ProgramPanelTest, PauseStopsOnThePathAndResumeFinishesAtTheSameGoal) {
  enable();
  panel_->setProgram(
      parse("  - move: {pose: [1.3, -0.62, 0.1], duration: 2.0}\n"
            "  - dwell: 0.1\n"));
  const double x0 = connection_->status().pose[0];
  ASSERT_TRUE(panel_->run()) << panel_->message().toStdString();
  waitFor([] { return false; }, 700ms);
  panel_->pause();
  ASSERT_TRUE(waitFor([&] { return runnerIs(ProgramRunner::State::kPaused); }, 2s))
      << panel_->runner().message().toStdString();
  // Said whole, on a row of its own under the buttons.
  const auto* progress = panel_->findChild<MessageLine*>("programProgress");
  ASSERT_NE(progress, nullptr);
  EXPECT_TRUE(progress->text().startsWith("paused at step 1 of 2"))
      << progress->text().toStdString();
  EXPECT_TRUE(progress->fits()) << progress->text().toStdString();
  const link::Status paused = connection_->status();
  EXPECT_EQ(paused.state, link::MachineState::kEnabled) << "held where it stopped";
  EXPECT_GT(paused.pose[0], x0 + 0.01) << "it had moved";
  EXPECT_LT(paused.pose[0], 1.3 - 0.01) << "and stopped short of the goal";
  waitFor([] { return false; }, 200ms);
  EXPECT_NEAR(connection_->status().pose[0], paused.pose[0], 1e-4) << "paused: no motion";
  ASSERT_TRUE(panel_->resume());
  ASSERT_TRUE(waitFor([&] { return runnerIs(ProgramRunner::State::kDone); }, 5s))
      << panel_->runner().message().toStdString();
  EXPECT_NEAR(connection_->status().pose[0], 1.3, 1e-3);
  EXPECT_NEAR(connection_->status().pose[2], 0.1, 1e-3);
  // Its measured peak says it holds the pause's stop (the prediction does not).
  // (A step run through shows the bare number: ARunGoesToTheEndWithTheStepHighlighted.)
  const QTableWidgetItem* measured = panel_->table()->item(0, 7);
  ASSERT_NE(measured, nullptr);
  EXPECT_EQ(measured->text(), QString::number(panel_->measuredPeak(0), 'f', 0) + " (paused)");
  EXPECT_TRUE(measured->toolTip().contains("pause")) << measured->toolTip().toStdString();
}

TEST_F(ProgramPanelTest, WithRepeatAMovesPredictedPeakIsItsLargestOverThePasses) {
  // Step 1 goes where the robot already is: nothing in pass 1, but pass 2 starts from step 2's
  // goal, and the measured peak beside it is over both passes.
  const link::Status s = connection_->status();
  char text[512];
  std::snprintf(text, sizeof text,
                "format: nacelle-program\nversion: 1\nrobot: archi\nrepeat: 2\nsteps:\n"
                "  - move: {pose: [%.6f, %.6f, %.6f], duration: 1.0}\n"
                "  - move: {pose: [1.2, -0.6, 0.3], duration: 1.0}\n",
                s.pose[0], s.pose[1], s.pose[2]);
  panel_->setProgram(config::parseProgram(text, "repeat.yaml"));
  ASSERT_TRUE(waitFor([&] { return !panel_->table()->item(0, 6)->text().isEmpty(); }, 2s));
  const QString first = panel_->table()->item(0, 6)->text();
  EXPECT_NE(first, "0 / 0 / 0") << "pass 2's move to step 1 is predicted too";
  EXPECT_GT(first.split(" / ").front().toDouble(), 10.0) << first.toStdString();
}

TEST_F(ProgramPanelTest, AnEstopDuringAProgramEndsItAndSaysWhere) {
  enable();
  panel_->setProgram(
      parse("  - move: {pose: [1.3, -0.62, 0.1], duration: 2.0}\n"
            "  - move: {pose: [1.1, -0.55, 0.5], duration: 1.0}\n"));
  ASSERT_TRUE(panel_->run());
  waitFor([] { return false; }, 500ms);
  QTest::mouseClick(window_->machinePanel()->estopButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return runnerIs(ProgramRunner::State::kFailed); }, 2s));
  EXPECT_TRUE(panel_->runner().message().startsWith("stopped at step 1 of 2"))
      << panel_->runner().message().toStdString();
  waitFor([] { return false; }, 300ms);
  EXPECT_EQ(connection_->status().state, link::MachineState::kEstop);
}

TEST_F(ProgramPanelTest, SavedItOpensTheSameAndAFailedSaveSaysWhy) {
  const program::Program p = parse(
      "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8, profile: quintic}\n"
      "  - dwell: 0.25\n"
      "  - strategy: {name: two-arm, blend: 0.1}\n");
  panel_->setProgram(p);
  const QString file = QString::fromStdString(::testing::TempDir() + rt_->name() + "-saved.yaml");
  ASSERT_TRUE(panel_->save(file)) << panel_->message().toStdString();
  panel_->setProgram(parse("  - dwell: 1\n"));
  ASSERT_TRUE(panel_->open(file)) << panel_->message().toStdString();
  ASSERT_EQ(panel_->program().steps.size(), 3u);
  EXPECT_EQ(panel_->program().steps[0].profile, trajectory::ProfileKind::kQuintic);
  EXPECT_EQ(panel_->program().steps[1].duration, 0.25);
  EXPECT_EQ(panel_->program().steps[2].blend, 0.1);
  EXPECT_FALSE(panel_->save("/nonexistent-folder/p.yaml"));
  EXPECT_TRUE(panel_->message().startsWith("cannot save")) << panel_->message().toStdString();
  EXPECT_FALSE(panel_->open("/nonexistent-folder/p.yaml"));
  EXPECT_TRUE(panel_->message().contains("no such file")) << panel_->message().toStdString();
}

class DextarProgramPanel : public testing::ConsoleFixture {};

TEST_F(DextarProgramPanel, TheExampleIsPreviewedAndRunsThroughTheCrossing) {
  startDextarConsole({1366, 768}, true);
  if (HasFatalFailure()) return;
  MainWindow& window = *window_;
  RtConnection& connection = *connection_;
  waitFor([] { return false; }, 100ms);
  ProgramPanel* panel = window.programPanel();
  ASSERT_NE(panel, nullptr);
  ASSERT_TRUE(panel->open(QString::fromStdString(
      (config::resourceDir() / "programs" / "dextar-cross-and-back.yaml").string())))
      << panel->message().toStdString();
  EXPECT_TRUE(panel->preview().ok) << panel->preview().problem;
  EXPECT_TRUE(panel->verdict().contains("of 8.0 N·m")) << panel->verdict().toStdString();
  EXPECT_TRUE(panel->table()->item(3, 6)->text().contains("motor"));
  // The crossing too: the multi-model law's torque along it, near the limit.
  const QString crossing = panel->table()->item(1, 6)->text();
  EXPECT_TRUE(crossing.contains("motor")) << crossing.toStdString();
  EXPECT_GT(crossing.section(' ', 0, 0).toDouble(), 5.0) << crossing.toStdString();
  EXPECT_LT(crossing.section(' ', 0, 0).toDouble(), 8.0) << crossing.toStdString();
  // An ARCHI program is refused, saying why.
  EXPECT_FALSE(panel->open(QString::fromStdString(
      (config::resourceDir() / "programs" / "archi-pick-and-back.yaml").string())));
  EXPECT_TRUE(panel->message().contains("a program for archi, not for dextar"))
      << panel->message().toStdString();
  ASSERT_TRUE(panel->open(QString::fromStdString(
      (config::resourceDir() / "programs" / "dextar-cross-and-back.yaml").string())));
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(
      waitFor([&] { return connection.status().state == link::MachineState::kEnabled; }, 2s));
  ASSERT_TRUE(panel->run()) << panel->message().toStdString();
  ASSERT_TRUE(waitFor([&] { return panel->runner().state() == ProgramRunner::State::kDone; }, 8s))
      << panel->runner().message().toStdString();
  EXPECT_EQ(connection.setting("assembly_mode"), 1.0) << "crossed twice, back in mode +1";
  EXPECT_NEAR(connection.status().pose[1], 0.15, 1e-3);
}

}  // namespace
}  // namespace nacelle::ui
