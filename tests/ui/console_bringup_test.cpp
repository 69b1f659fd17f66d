// SPDX-License-Identifier: GPL-3.0-or-later
// A newly wired robot's bring-up in the console, offscreen against a real nacelle-rt started
// with a reference-pose config (hardware.homing: reference-pose): Home… shows while the
// machine is not homed and homes it at the pose typed, a Home with the drives on is refused in
// view, the Direction check window follows each drive's measured position and marks its
// direction, and commissioning mode is entered and left from the Machine menu.
#include <gtest/gtest.h>

#include <numbers>

#include <QAction>
#include <QDockWidget>
#include <QFontMetrics>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "model/direction_check.hpp"
#include "panels/home_dialog.hpp"
#include "panels/jog_panel.hpp"
#include "panels/value_field.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"
#include "support/console_fixture.hpp"
#include "units/angles.hpp"
#include "window/direction_check_window.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using testing::ConsoleFixture;

/// `robot`'s shipped config, homed by reference pose at `reference` (a reference_pose value,
/// empty: the robot's default), written to a file of its own.
std::string referencePoseConfig(const char* robot, const std::string& reference) {
  std::string text = nacelle::testing::readFile(config::defaultRobotConfig(robot).string());
  const std::string backend = "  backend: sim\n";
  const std::size_t at = text.find(backend);
  EXPECT_NE(at, std::string::npos) << "the shipped config has no hardware.backend line";
  text.insert(at + backend.size(),
              "  homing: reference-pose\n" +
                  (reference.empty() ? std::string() : "  reference_pose: " + reference + "\n"));
  const std::string file =
      ::testing::TempDir() + nacelle::testing::uniqueName("reference-pose") + ".yaml";
  std::ofstream(file) << text;
  return file;
}

void raiseDock(MainWindow& window, const QString& title) {
  for (QDockWidget* d : window.findChildren<QDockWidget*>())
    if (d->windowTitle() == title) d->raise();
  waitFor([] { return false; }, 100ms);
}

// ---- the direction check's rows, no widgets --------------------------------------------------

TEST(DirectionMark, PastEitherThresholdItIsThatSidesAndInBetweenTheLastOneStands) {
  using enum DirectionMark;
  EXPECT_EQ(nextDirectionMark(kNotYet, 4.9, 5.0), kNotYet);
  EXPECT_EQ(nextDirectionMark(kNotYet, -4.9, 5.0), kNotYet);
  EXPECT_EQ(nextDirectionMark(kNotYet, 5.1, 5.0), kGrows);
  EXPECT_EQ(nextDirectionMark(kGrows, 1.0, 5.0), kGrows) << "let go of, it keeps what it showed";
  EXPECT_EQ(nextDirectionMark(kGrows, -5.1, 5.0), kShrinks);
  EXPECT_EQ(nextDirectionMark(kShrinks, 0.0, 5.0), kShrinks);
}

TEST(DirectionCheck, ArchisCarriagesInMillimetresFromTheFirstSample) {
  DirectionCheck check(4, 1e3, "mm", 5.0);  // ARCHI's carriages
  EXPECT_EQ(check.drives(), 4u);
  EXPECT_STREQ(check.unit(), "mm");
  std::array<double, 4> q{};
  for (int i = 0; i < 4; ++i) q[i] = 0.1 * (i + 1);
  check.update(q);
  ASSERT_TRUE(check.started());
  EXPECT_DOUBLE_EQ(check.position(0), 100.0);
  EXPECT_DOUBLE_EQ(check.change(0), 0.0);
  q[0] += 0.006;  // pushed +6 mm: right
  q[1] -= 0.006;  // −6 mm: the wrong sign
  q[2] += 0.004;  // not far enough yet
  check.update(q);
  EXPECT_NEAR(check.change(0), 6.0, 1e-9);
  EXPECT_EQ(check.mark(0), DirectionMark::kGrows);
  EXPECT_EQ(check.mark(1), DirectionMark::kShrinks);
  EXPECT_EQ(check.mark(2), DirectionMark::kNotYet);
  EXPECT_EQ(check.mark(3), DirectionMark::kNotYet);
  check.restart();
  check.update(q);
  EXPECT_DOUBLE_EQ(check.change(0), 0.0) << "started again from here";
  EXPECT_EQ(check.mark(0), DirectionMark::kNotYet);
}

TEST(DirectionCheck, DextarsMotorsInDegreesPastThree) {
  DirectionCheck check(2, 180.0 / std::numbers::pi, "deg", 3.0);  // DexTAR's motors
  EXPECT_EQ(check.drives(), 2u);
  EXPECT_STREQ(check.unit(), "deg");
  std::array<double, 4> q{};
  check.update(q);
  q[0] = units::radians(3.5);
  q[1] = units::radians(-2.0);
  check.update(q);
  EXPECT_NEAR(check.change(0), 3.5, 1e-9);
  EXPECT_EQ(check.mark(0), DirectionMark::kGrows);
  EXPECT_EQ(check.mark(1), DirectionMark::kNotYet) << "2° is within a hand's slack";
}

// ---- the console against a robot homed by reference pose ----------------------------------

class ConsoleBringUp : public ConsoleFixture {
 protected:
  void SetUp() override {
    // The simulated robot rests at the paper's start; the machine assumes it at the
    // reference pose until it is homed there.
    config_ = referencePoseConfig(
        "archi", "{value: [1.0, -0.52, 1.4], unit: \"m, m, rad\", source: assumed}");
    startConsole({"--config", config_, "--home", "0.95,-0.5,1.5707963"});
  }
  void TearDown() override { std::filesystem::remove(config_); }

  HomeDialog* openHomeDialog() {
    MachinePanel* machine = window_->machinePanel();
    EXPECT_TRUE(waitFor([&] { return machine->homeButton()->isVisible(); }, 2s));
    QTest::mouseClick(machine->homeButton(), Qt::LeftButton);
    return machine->homeDialog();
  }

  std::string config_;
};

TEST_F(ConsoleBringUp, HomeShowsWhileNotHomedAndHomesAtTheFixturePoseTyped) {
  MachinePanel* machine = window_->machinePanel();
  ASSERT_TRUE(waitFor([&] { return machine->homeButton()->isVisible(); }, 2s))
      << "not homed: Home… in view";
  EXPECT_EQ(connection_->status().homed, 0u);
  EXPECT_EQ(machine->stateText(), "DISABLED · NOT HOMED");
  HomeDialog* dialog = openHomeDialog();
  ASSERT_NE(dialog, nullptr);
  ASSERT_TRUE(dialog->isVisible());
  EXPECT_EQ(dialog->windowModality(), Qt::NonModal) << "the E-STOP stays in reach";
  EXPECT_FALSE(dialog->isModal());
  // Filled with what the machine estimates: before homing, the reference pose.
  EXPECT_NEAR(dialog->field(0)->value(), 1.0, 1e-4);
  EXPECT_NEAR(dialog->field(1)->value(), -0.52, 1e-4);
  EXPECT_NEAR(dialog->field(2)->value(), 1.4, 1e-4);
  // The fixture is where the robot really rests.
  dialog->field(0)->setValue(0.95);
  dialog->field(1)->setValue(-0.5);
  dialog->field(2)->setValue(1.5708);
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return connection_->status().homed == 1u; }, 2s))
      << machine->messageText().toStdString();
  EXPECT_TRUE(machine->messageText().startsWith(
      "homed at (0.9500, -0.5000, 1.5708), drive offsets moved by"))
      << machine->messageText().toStdString();
  EXPECT_FALSE(dialog->isVisible()) << "its work done";
  ASSERT_TRUE(waitFor([&] { return !machine->homeButton()->isVisible(); }, 1s))
      << "homed: Home… goes";
  EXPECT_EQ(machine->stateText(), "DISABLED");
  ASSERT_TRUE(waitFor([&] { return std::abs(connection_->status().pose[0] - 0.95) < 1e-3; }, 1s))
      << "the estimate is the fixture's pose: " << connection_->status().pose[0];
  EXPECT_NEAR(connection_->status().pose[2], 1.5708, 1e-3);
}

TEST_F(ConsoleBringUp, AHomeWithTheDrivesOnIsRefusedInViewAndLeavesItNotHomed) {
  enable();
  MachinePanel* machine = window_->machinePanel();
  EXPECT_EQ(machine->stateText(), "ENABLED · NOT HOMED");
  HomeDialog* dialog = openHomeDialog();
  ASSERT_NE(dialog, nullptr);
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  ASSERT_TRUE(replied(*connection_));
  EXPECT_TRUE(machine->messageText().startsWith("refused: home with the drives off"))
      << machine->messageText().toStdString();
  EXPECT_EQ(dialog->replyText(), machine->messageText()) << "said where the operator looks too";
  EXPECT_TRUE(dialog->isVisible()) << "to try again once the drives are off";
  waitFor([] { return false; }, 100ms);
  EXPECT_EQ(connection_->status().homed, 0u);
  EXPECT_TRUE(machine->homeButton()->isVisible());
}

TEST_F(ConsoleBringUp, APoseOutOfRangeIsNotSent) {
  HomeDialog* dialog = openHomeDialog();
  ASSERT_NE(dialog, nullptr);
  dialog->field(0)->setValue(12.0);
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  EXPECT_TRUE(dialog->replyText().contains("not sent")) << dialog->replyText().toStdString();
  waitFor([] { return false; }, 100ms);
  EXPECT_EQ(connection_->status().homed, 0u);
}

TEST_F(ConsoleBringUp, TheDirectionCheckFollowsADriveJogBothWays) {
  auto* action = window_->findChild<QAction*>("directionCheckAction");
  ASSERT_NE(action, nullptr) << "Machine → Direction check…";
  action->trigger();
  DirectionCheckWindow* check = window_->directionCheckWindow();
  ASSERT_NE(check, nullptr);
  ASSERT_TRUE(check->isVisible());
  EXPECT_EQ(check->windowModality(), Qt::NonModal) << "the E-STOP stays in reach";
  const QPushButton* estop = window_->machinePanel()->estopButton();
  EXPECT_FALSE(
      check->frameGeometry().intersects(QRect(estop->mapToGlobal(QPoint(0, 0)), estop->size())))
      << "it opens beside the Machine panel's E-STOP, not over its edge, at 1366 × 768";
  QTableWidget* table = check->table();
  ASSERT_EQ(table->rowCount(), 4);
  for (int row = 0; row < 4; ++row) {
    EXPECT_EQ(table->item(row, DirectionCheckWindow::kDrive)->text(),
              QString("carriage %1").arg(row + 1));
    EXPECT_EQ(table->item(row, DirectionCheckWindow::kInstruction)->text(),
              QString("push carriage %1 towards +x: it must grow").arg(row + 1));
  }
  // With the drives off the positions come in, live: the point of the check.
  ASSERT_TRUE(waitFor([&] { return check->check().started(); }, 1s));
  EXPECT_TRUE(check->stateText().startsWith("drives off")) << check->stateText().toStdString();
  EXPECT_NE(table->item(0, DirectionCheckWindow::kPosition)->text(), "—");
  EXPECT_EQ(table->item(0, DirectionCheckWindow::kMark)->text(), "not moved yet");
  EXPECT_TRUE(check->poseText().contains("not homed")) << check->poseText().toStdString();

  // A simulated carriage cannot be pushed by hand: drive 1's jog moves it instead.
  enable();
  EXPECT_TRUE(waitFor([&] { return check->stateText().startsWith("drives ON"); }, 1s))
      << check->stateText().toStdString();
  raiseDock(*window_, "Jog");
  const auto jogDrive1 = [&](int direction) {
    window_->jogPanel()->startJog(3, direction);  // axis 3: drive 1
    waitFor([] { return false; }, 800ms);         // 20 mm/s unhomed
    window_->jogPanel()->stopJog();
    ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 1s));
    waitFor([] { return false; }, 100ms);
  };
  jogDrive1(+1);
  EXPECT_GT(check->check().change(0), 5.0) << window_->jogPanel()->reason().toStdString();
  EXPECT_TRUE(table->item(0, DirectionCheckWindow::kChange)->text().startsWith("+"));
  EXPECT_EQ(table->item(0, DirectionCheckWindow::kMark)->text(), "grows ✓");
  QTest::mouseClick(check->startAgainButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor(
      [&] { return table->item(0, DirectionCheckWindow::kMark)->text() == "not moved yet"; }, 1s));
  jogDrive1(-1);
  EXPECT_LT(check->check().change(0), -5.0);
  EXPECT_EQ(table->item(0, DirectionCheckWindow::kMark)->text(),
            "shrinks ✗ — check position-scale's sign");
}

TEST_F(ConsoleBringUp, TheDirectionCheckStartsAgainOnceHomed) {
  window_->openDirectionCheck();
  DirectionCheckWindow* check = window_->directionCheckWindow();
  ASSERT_TRUE(waitFor([&] { return check->check().started(); }, 1s));
  HomeDialog* dialog = openHomeDialog();
  ASSERT_NE(dialog, nullptr);
  dialog->field(0)->setValue(0.95);
  dialog->field(1)->setValue(-0.5);
  dialog->field(2)->setValue(1.5708);
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return connection_->status().homed == 1u; }, 2s));
  waitFor([] { return false; }, 300ms);
  // Homing moved every offset (the fixture is 5 cm from the reference pose): no hand did.
  for (int row = 0; row < 4; ++row)
    EXPECT_EQ(check->table()->item(row, DirectionCheckWindow::kMark)->text(), "not moved yet")
        << "carriage " << row + 1 << " changed " << check->check().change(row) << " mm";
  EXPECT_FALSE(check->poseText().contains("not homed"));
}

TEST_F(ConsoleBringUp, CommissioningModeIsEnteredAndLeftFromTheMachineMenu) {
  auto* action = window_->findChild<QAction*>("commissioningAction");
  ASSERT_NE(action, nullptr);
  EXPECT_EQ(action->text(), "Enter commissioning mode");
  action->trigger();
  ASSERT_TRUE(waitFor([&] { return connection_->status().commissioning > 0.0; }, 1s))
      << window_->machinePanel()->messageText().toStdString();
  ASSERT_TRUE(waitFor([&] { return action->text().startsWith("Leave"); }, 1s));
  action->trigger();
  EXPECT_TRUE(waitFor([&] { return connection_->status().commissioning == 0.0; }, 1s));
  EXPECT_TRUE(waitFor([&] { return action->text() == "Enter commissioning mode"; }, 1s));
}

// ---- DexTAR: two motors, a point -------------------------------------------------------------

class DextarBringUp : public ConsoleFixture {
 protected:
  void SetUp() override {
    config_ = referencePoseConfig("dextar", "{value: [0.02, 0.14], unit: m, source: assumed}");
    startDextarConsole({1366, 768}, false, {"--config", config_});
  }
  void TearDown() override { std::filesystem::remove(config_); }

  std::string config_;
};

TEST_F(DextarBringUp, HomeAsksForAPointAndTheDirectionCheckForTwoMotors) {
  MachinePanel* machine = window_->machinePanel();
  ASSERT_TRUE(waitFor([&] { return machine->homeButton()->isVisible(); }, 2s));
  // DexTAR's column is narrower than ARCHI's: the long state is set smaller, not cut.
  ASSERT_EQ(machine->stateText(), "DISABLED · NOT HOMED");
  const auto* state = machine->findChild<QLabel*>("machineState");
  ASSERT_NE(state, nullptr);
  EXPECT_LE(QFontMetrics(state->font()).horizontalAdvance(state->text()),
            state->contentsRect().width());
  QTest::mouseClick(machine->homeButton(), Qt::LeftButton);
  HomeDialog* dialog = machine->homeDialog();
  ASSERT_NE(dialog, nullptr);
  EXPECT_EQ(dialog->field(2), nullptr) << "a point: no θ";
  EXPECT_NEAR(dialog->field(0)->value(), 0.02, 1e-4);
  EXPECT_NEAR(dialog->field(1)->value(), 0.14, 1e-4);
  window_->openDirectionCheck();
  DirectionCheckWindow* check = window_->directionCheckWindow();
  QTableWidget* table = check->table();
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_EQ(table->item(1, DirectionCheckWindow::kDrive)->text(), "motor 2");
  EXPECT_EQ(table->item(1, DirectionCheckWindow::kInstruction)->text(),
            "turn motor 2 counter-clockwise: it must grow");
  EXPECT_TRUE(table->horizontalHeaderItem(DirectionCheckWindow::kPosition)->text().contains("deg"));
  ASSERT_TRUE(waitFor([&] { return check->check().started(); }, 1s));
  // The simulated robot rests at (0, 0.15): that is the fixture.
  dialog->field(0)->setValue(0.0);
  dialog->field(1)->setValue(0.15);
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return connection_->status().homed == 1u; }, 2s))
      << machine->messageText().toStdString();
  EXPECT_TRUE(machine->messageText().contains("motor offsets moved by"))
      << machine->messageText().toStdString();
}

// ---- DexTAR homed on its switches, the simulated lab's switches and index marks ----------

/// The shipped DexTAR config homed on switches with index pulses, and the simulation's switches
/// a few degrees above where the motors rest at (0.02, 0.14), each index 0.01 rad below.
std::string switchHomingConfig() {
  const config::DextarConfig nominal =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  five_bar::Joints q0;
  EXPECT_TRUE(five_bar::FiveBarKinematics(nominal.model).inverse({0.02, 0.14}, q0));
  const double switch_at[2] = {q0[0] + 0.05, q0[1] + 0.04};
  const double index_at[2] = {switch_at[0] - 0.01, switch_at[1] - 0.01};
  std::string text = nacelle::testing::readFile(config::defaultRobotConfig("dextar").string());
  char hardware[400], simulation[400];
  std::snprintf(hardware, sizeof hardware,
                "  homing: switches\n"
                "  home_switch_position: {value: [%.9f, %.9f], unit: rad, source: assumed}\n"
                "  home_search_velocity: {value: [0.2, 0.2], unit: rad/s, source: assumed}\n"
                "  home_use_index: true\n",
                index_at[0], index_at[1]);
  std::snprintf(simulation, sizeof simulation,
                "  home_switch_at: {value: [%.9f, %.9f], unit: rad, source: assumed}\n"
                "  index_at: {value: [%.9f, %.9f], unit: rad, source: assumed}\n"
                "  encoder_shift: {value: [0.37, -0.52], unit: rad, source: assumed}\n",
                switch_at[0], switch_at[1], index_at[0], index_at[1]);
  const std::string backend = "  backend: sim\n";
  text.insert(text.find(backend) + backend.size(), hardware);
  const std::string section = "simulation:\n";
  text.insert(text.find(section) + section.size(), simulation);
  const std::string file =
      ::testing::TempDir() + nacelle::testing::uniqueName("switch-homing") + ".yaml";
  std::ofstream(file) << text;
  return file;
}

class DextarSwitchHoming : public ConsoleFixture {
 protected:
  void SetUp() override {
    config_ = switchHomingConfig();
    startDextarConsole({1366, 768}, false, {"--config", config_, "--home", "0.02,0.14"});
  }
  void TearDown() override { std::filesystem::remove(config_); }

  std::string config_;
};

TEST_F(DextarSwitchHoming, HomeOnSwitchesRunsTheSequenceAndEndsAtTheReferencePoint) {
  MachinePanel* machine = window_->machinePanel();
  ASSERT_TRUE(waitFor([&] { return machine->homeButton()->isVisible(); }, 2s));
  EXPECT_EQ(connection_->status().homing, link::HomingMethod::kSwitches);
  QTest::mouseClick(machine->homeButton(), Qt::LeftButton);
  HomeDialog* dialog = machine->homeDialog();
  ASSERT_NE(dialog, nullptr);
  EXPECT_EQ(dialog->windowTitle(), "Home on the switches");
  EXPECT_EQ(dialog->field(0), nullptr) << "nothing to type";
  EXPECT_EQ(dialog->homeButton()->objectName(), "homeSwitchesButton");
  // With the motors off it is refused, saying why, in the dialog.
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  ASSERT_TRUE(replied(*connection_));
  EXPECT_TRUE(dialog->replyText().contains("needs the drives enabled"))
      << dialog->replyText().toStdString();
  enable();
  QTest::mouseClick(dialog->homeButton(), Qt::LeftButton);
  ASSERT_TRUE(replied(*connection_));
  EXPECT_TRUE(dialog->replyText().startsWith("homing:")) << dialog->replyText().toStdString();
  ASSERT_TRUE(waitFor([&] { return connection_->status().homed == 1u; }, 15s))
      << machine->messageText().toStdString();
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 10s))
      << "the final move ends";
  EXPECT_FALSE(dialog->isVisible()) << "homed: nothing left to do in it";
  EXPECT_FALSE(machine->homeButton()->isVisible());
  EXPECT_EQ(machine->messageText(), "homed on the switches");
  const link::Status s = connection_->status();
  EXPECT_NEAR(s.pose[0], 0.0, 1e-3) << "at the reference point";
  EXPECT_NEAR(s.pose[1], 0.15, 1e-3);
}

}  // namespace
}  // namespace nacelle::ui
