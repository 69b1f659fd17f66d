// The operator console offscreen against a real nacelle-rt: connect, enable, a held jog
// button moves the robot and its release stops it, e-stop, a preset fills the plots, a
// strategy change reaches the RT, a killed RT shows as lost and disables the controls.
// Screenshots of the window go to the build folder.
#include <gtest/gtest.h>

#include <QApplication>
#include <QPushButton>
#include <QTest>
#include <csignal>

#include "config/archi_config.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "integration/rt_process.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/strategy_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "plots/live_plot.hpp"
#include "window/main_window.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;

/// Processes events until `done()` or `timeout`.
template <class Done>
bool waitFor(Done done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    if (done()) return true;
    QTest::qWait(5);
  }
  return done();
}

void screenshot(QWidget& window, const char* name) {
  window.grab().save(QString(NACELLE_SCREENSHOT_DIR) + "/" + name + ".png");
}

class MainWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rt_ = std::make_unique<testing::RtProcess>(testing::uniqueName("gui"),
                                               std::vector<std::string>{"--home", "1.1,-0.55,0.5"});
    ASSERT_TRUE(rt_->ready()) << rt_->log();
    RtConnection::Options options;
    options.name = QString::fromStdString(rt_->name());
    options.attach_only = true;
    connection_ = std::make_unique<RtConnection>(options);
    window_ = std::make_unique<MainWindow>(
        *connection_, config::loadArchiModel(config::defaultRobotConfig("archi")));
    window_->resize(1500, 900);
    window_->show();
    connection_->start();
    ASSERT_TRUE(waitFor([&] { return connection_->connected(); }, 3s));
  }

  link::MachineState state() const { return connection_->status().state; }

  std::unique_ptr<testing::RtProcess> rt_;
  std::unique_ptr<RtConnection> connection_;
  std::unique_ptr<MainWindow> window_;
};

TEST_F(MainWindowTest, EnableJogHoldAndReleaseThenEstop) {
  MachinePanel* machine = window_->machinePanel();
  EXPECT_TRUE(machine->enableButton()->isEnabled());
  QTest::mouseClick(machine->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  EXPECT_EQ(machine->stateText(), "ENABLED");
  ASSERT_TRUE(waitFor([&] { return window_->samplesShown() > 100; }, 2s));
  const double x0 = window_->lastSample().x[0];

  QPushButton* plus_x = window_->jogPanel()->button(0, +1);
  QTest::mousePress(plus_x, Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
  waitFor([] { return false; }, 600ms);  // held: the panel refreshes the dead-man
  EXPECT_EQ(state(), link::MachineState::kMoving) << "a held button keeps jogging";
  QTest::mouseRelease(plus_x, Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 1s));
  waitFor([] { return false; }, 200ms);
  const double x1 = window_->lastSample().x[0];
  EXPECT_GT(x1 - x0, 0.01) << "0.05 m/s for 0.6 s";
  waitFor([] { return false; }, 300ms);
  EXPECT_NEAR(window_->lastSample().x[0], x1, 2e-4) << "released: it stays";
  screenshot(*window_, "nacelle-jog");

  QApplication::setActiveWindow(window_.get());
  QTest::keyClick(window_.get(), Qt::Key_Escape);  // e-stop on Esc
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kDisabled; }, 1s));
  EXPECT_TRUE(machine->enableButton()->isEnabled());
}

TEST_F(MainWindowTest, PresetRunsAndThePlotsFill) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  ASSERT_TRUE(window_->strategyPanel()->select(2));  // min-inf
  ASSERT_TRUE(waitFor([&] { return connection_->status().strategy == 2u; }, 1s));
  ASSERT_TRUE(window_->trajectoryPanel()->runPreset(0))
      << window_->trajectoryPanel()->lastMessage().toStdString();
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 10s));
  waitFor([] { return false; }, 200ms);
  EXPECT_NEAR(connection_->status().pose[0], 1.35, 1e-3);
  EXPECT_GT(window_->forcePlot()->pointCount(0), 5000) << "several seconds at 2 kHz";
  EXPECT_EQ(window_->samplesMissed(), 0u);
  screenshot(*window_, "nacelle-preset");
}

TEST_F(MainWindowTest, KilledRtShowsLostAndDisablesTheControls) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  rt_->kill9();
  ASSERT_TRUE(waitFor([&] { return !connection_->connected(); }, 2s));
  EXPECT_EQ(window_->machinePanel()->stateText(), "RT LOST");
  EXPECT_FALSE(window_->machinePanel()->disableButton()->isEnabled());
  EXPECT_FALSE(window_->machinePanel()->estopButton()->isEnabled());
  EXPECT_FALSE(window_->jogPanel()->isEnabled());
  EXPECT_FALSE(window_->trajectoryPanel()->isEnabled());
  screenshot(*window_, "nacelle-lost");
}

}  // namespace
}  // namespace nacelle::ui

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
