// SPDX-License-Identifier: GPL-3.0-or-later
// The operator console offscreen against a real nacelle-rt: connect, enable, a held jog
// button moves the robot and its release stops it, e-stop, a preset fills the plots, a
// strategy change reaches the RT, a killed RT shows as lost and disables the controls.
// Screenshots of the window go to the build folder.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPointer>
#include <QPushButton>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>
#include <algorithm>
#include <csignal>
#include <cstring>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "integration/rt_process.hpp"
#include "panels/comparison_panel.hpp"
#include "panels/dextar_panel.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/strategy_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "plots/live_plot.hpp"
#include "support/commands.hpp"
#include "support/console_fixture.hpp"
#include "support/qt_wait.hpp"
#include "telemetry/comparison_report.hpp"
#include "telemetry/telemetry_channels.hpp"

#include <qcustomplot.h>
#include <thread>
#include "window/main_window.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;

void screenshot(QWidget& window, const char* name) {
  window.grab().save(QString(NACELLE_SCREENSHOT_DIR) + "/" + name + ".png");
}

class MainWindowTest : public testing::ConsoleFixture {
 protected:
  void SetUp() override { startConsole({"--home", "1.1,-0.55,0.5"}, {1500, 900}); }
};

TEST_F(MainWindowTest, EnableJogHoldAndReleaseThenEstop) {
  MachinePanel* machine = window_->machinePanel();
  EXPECT_TRUE(machine->enableButton()->isEnabled());
  QTest::mouseClick(machine->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  EXPECT_EQ(machine->stateText(), "ENABLED");
  ASSERT_TRUE(waitFor([&] { return window_->samplesShown() > 100; }, 2s));
  const double x0 = window_->lastValue("pose_x");

  QPushButton* plus_x = window_->jogPanel()->button(0, +1);
  QTest::mousePress(plus_x, Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
  waitFor([] { return false; }, 600ms);  // held: the panel refreshes the dead-man
  EXPECT_EQ(state(), link::MachineState::kMoving) << "a held button keeps jogging";
  QTest::mouseRelease(plus_x, Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 1s));
  waitFor([] { return false; }, 200ms);
  const double x1 = window_->lastValue("pose_x");
  EXPECT_GT(x1 - x0, 0.01) << "0.05 m/s for 0.6 s";
  waitFor([] { return false; }, 300ms);
  EXPECT_NEAR(window_->lastValue("pose_x"), x1, 2e-4) << "released: it stays";
  screenshot(*window_, "nacelle-jog");

  QApplication::setActiveWindow(window_.get());
  QTest::keyClick(window_.get(), Qt::Key_Escape);  // e-stop on Esc
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 1s));
  ASSERT_TRUE(waitFor([&] { return machine->resetButton()->isEnabled(); }, 1s));
  EXPECT_TRUE(machine->stateText().startsWith("E-STOP")) << machine->stateText().toStdString();
  EXPECT_FALSE(machine->enableButton()->isEnabled()) << "latched: reset first";
  QTest::mouseClick(machine->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kDisabled; }, 1s));
  ASSERT_TRUE(waitFor([&] { return machine->enableButton()->isEnabled(); }, 1s));
}

TEST_F(MainWindowTest, KeyboardJogRunsWhileTheKeyIsHeld) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  QApplication::setActiveWindow(window_.get());
  QTest::keyPress(window_.get(), Qt::Key_Up, Qt::ControlModifier);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
  waitFor([] { return false; }, 400ms);
  EXPECT_EQ(state(), link::MachineState::kMoving);
  QTest::keyRelease(window_.get(), Qt::Key_Up, Qt::ControlModifier);
  EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 1s));
  EXPECT_FALSE(window_->jogPanel()->jogging());
}

TEST_F(MainWindowTest, PresetRunsAndThePlotsFill) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  window_->robotPanel<StrategyPanel>()->select(2);  // min-inf
  ASSERT_TRUE(waitFor([&] { return connection_->setting("strategy") == 2.0; }, 1s));
  window_->robotPanel<TrajectoryPanel>()->runPreset(0);
  ASSERT_TRUE(replied(*connection_));
  ASSERT_EQ(window_->robotPanel<TrajectoryPanel>()->lastMessage(), "running archi-paper");
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 10s));
  waitFor([] { return false; }, 200ms);
  EXPECT_NEAR(connection_->status().pose[0], 1.35, 1e-3) << rt_->log();
  EXPECT_GT(window_->forcePlot()->sampleCount(0), 5000u) << "several seconds at 2 kHz";
  EXPECT_LE(window_->forcePlot()->pointCount(0), 2 * LivePlot::kColumns + 100)
      << "drawn decimated per column";
  EXPECT_EQ(window_->samplesMissed(), 0u);
  screenshot(*window_, "nacelle-preset");
  // Export as the operator would: PNG and SVG.
  const std::string base = ::testing::TempDir() + rt_->name() + "-forces";
  ASSERT_TRUE(window_->forcePlot()->exportImage(QString::fromStdString(base + ".png")));
  ASSERT_TRUE(window_->forcePlot()->exportImage(QString::fromStdString(base + ".svg")));
  EXPECT_NE(nacelle::testing::readFile(base + ".svg").find("<svg"), std::string::npos);
  EXPECT_GT(nacelle::testing::readFile(base + ".png").size(), 5000u);
}

TEST_F(MainWindowTest, RecordingWritesAGapFreeCsvWhilePlotsRun) {
  const std::string file = ::testing::TempDir() + rt_->name() + "-recording.csv";
  ASSERT_TRUE(window_->startRecording(QString::fromStdString(file)));
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  window_->robotPanel<TrajectoryPanel>()->runPreset(1);
  ASSERT_TRUE(replied(*connection_));
  ASSERT_EQ(window_->robotPanel<TrajectoryPanel>()->lastMessage(), "running archi-paper-return");
  ASSERT_TRUE(waitFor(
      [&] {
        return state() == link::MachineState::kEnabled && window_->recorder().samples() > 4000;
      },
      10s));
  // The badge is in the status bar, where the operator looks, with the time and the count.
  EXPECT_TRUE(window_->recordingText().startsWith("● REC 00:0"))
      << window_->recordingText().toStdString();
  QLabel* badge = nullptr;
  for (QLabel* l : window_->statusBar()->findChildren<QLabel*>())
    if (l->text() == window_->recordingText()) badge = l;
  EXPECT_NE(badge, nullptr) << "not in the status bar";
  const RecordingSummary summary = window_->stopRecording();
  EXPECT_TRUE(window_->recordingText().isEmpty());
  EXPECT_EQ(summary.missed, 0u);
  EXPECT_FALSE(summary.write_error);
  EXPECT_EQ(summary.last_cycle - summary.first_cycle + 1, summary.samples);

  std::FILE* in = std::fopen(file.c_str(), "r");
  ASSERT_NE(in, nullptr);
  std::vector<char> line(16384);
  ASSERT_TRUE(std::fgets(line.data(), static_cast<int>(line.size()), in));
  const std::string header(line.data());
  EXPECT_EQ(header.rfind("cycle,time,state,", 0), 0u);
  // The machine's channels by name, with their units: ARCHI's forces, its pose error.
  EXPECT_NE(header.find(",F1[N],F2[N],F3[N],F4[N],"), std::string::npos) << header;
  EXPECT_NE(header.find(",error_theta[rad],"), std::string::npos) << header;
  const auto columns = [](const char* text) {
    return std::count(text, text + std::strlen(text), ',') + 1;
  };
  const auto header_columns = columns(header.c_str());
  EXPECT_EQ(header_columns,
            6 + static_cast<long>(link::LinkMonitor(rt_->name()).channels().size()));
  std::uint64_t rows = 0, previous = 0, gaps = 0;
  bool moved = false;
  while (std::fgets(line.data(), static_cast<int>(line.size()), in)) {
    unsigned long long cycle = 0;
    double time = 0.0;
    unsigned machine_state = 0, motion = 0;
    ASSERT_EQ(std::sscanf(line.data(), "%llu,%lf,%u,%u", &cycle, &time, &machine_state, &motion),
              4);
    EXPECT_EQ(columns(line.data()), header_columns) << "every row has every column";
    if (rows > 0 && cycle != previous + 1) ++gaps;
    previous = cycle;
    moved = moved || (machine_state == static_cast<unsigned>(link::MachineState::kMoving) &&
                      motion == static_cast<unsigned>(link::MotionKind::kTrajectory));
    ++rows;
  }
  std::fclose(in);
  EXPECT_EQ(rows, summary.samples);
  EXPECT_EQ(gaps, 0u) << "the cycle numbers prove no sample was lost";
  EXPECT_TRUE(moved);
}

TEST_F(MainWindowTest, ValidateShowsWhyAMoveWouldBeRefused) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  // The default goal (1.2, -0.6, 0.5) in 1 s is fine; the same in 0.05 s is not.
  EXPECT_TRUE(window_->robotPanel<TrajectoryPanel>()->validate())
      << window_->robotPanel<TrajectoryPanel>()->lastMessage().toStdString();
  auto* duration = window_->robotPanel<TrajectoryPanel>()->findChild<QDoubleSpinBox*>();
  ASSERT_NE(duration, nullptr);
  for (auto* box : window_->robotPanel<TrajectoryPanel>()->findChildren<QDoubleSpinBox*>())
    if (box->suffix() == " s") box->setValue(0.05);
  EXPECT_FALSE(window_->robotPanel<TrajectoryPanel>()->validate());
  EXPECT_TRUE(window_->robotPanel<TrajectoryPanel>()->lastMessage().contains("limit"))
      << window_->robotPanel<TrajectoryPanel>()->lastMessage().toStdString();
  // nacelle-rt agrees: the move is refused for the same reason.
  window_->robotPanel<TrajectoryPanel>()->runMove();
  ASSERT_TRUE(replied(*connection_));
  EXPECT_TRUE(window_->robotPanel<TrajectoryPanel>()->lastMessage().startsWith("refused"));
  EXPECT_TRUE(window_->robotPanel<TrajectoryPanel>()->lastMessage().contains("limit"));
}

TEST_F(MainWindowTest, CompareOnThisMoveFillsTheTableWithWhatTheRtMeasured) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  ComparisonPanel* panel = window_->robotPanel<ComparisonPanel>();
  panel->compare(1);  // the paper's return move, once per strategy
  ASSERT_TRUE(waitFor([&] { return !panel->comparing(); }, 60s));
  const link::Status s = connection_->status();
  ASSERT_EQ(s.experiment.state, link::ExperimentState::kDone) << s.experiment.text;
  // What it measured, read back by the names of the segment's report table.
  const telemetry::ComparisonReport report =
      telemetry::ChannelReader<telemetry::ComparisonReport>(connection_->reportChannels())
          .read(s.experiment.values);
  for (int k = 0; k < 3; ++k) {
    const double shown = panel->measuredTable()->item(k, 1)->text().toDouble();
    EXPECT_NEAR(shown, report.runs[k].peak_force, 0.05) << "row " << k;
  }
  EXPECT_LT(report.runs[2].peak_force, report.runs[1].peak_force);
  // The live table shows every strategy computed on the same state, once its tab is shown
  // (hidden, it is not computed).
  for (QDockWidget* d : window_->findChildren<QDockWidget*>())
    if (d->isAncestorOf(panel)) d->raise();
  EXPECT_TRUE(waitFor(
      [&] {
        const QTableWidgetItem* item = panel->liveTable()->item(2, 9);
        return item != nullptr && !item->text().isEmpty();
      },
      2s));
  // Every cell holds what its header says.
  QTableWidget* live = panel->liveTable();
  const auto header = [&](int c) { return live->horizontalHeaderItem(c)->text().toStdString(); };
  const auto cell = [&](int r, int c) { return live->item(r, c)->text().toDouble(); };
  ASSERT_EQ(live->columnCount(), 10);
  EXPECT_EQ(header(3), "paper (N)");
  EXPECT_EQ(header(4), "RMS (N)");
  EXPECT_EQ(header(9), "margin to 750 N");
  const double paper[3] = {152, 141, 120};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(cell(k, 3), paper[k]) << "row " << k;
    EXPECT_LE(cell(k, 4), cell(k, 1)) << "RMS at most the peak, row " << k;
    double per_drive = 0.0;
    for (int i = 0; i < 4; ++i) per_drive = std::max(per_drive, cell(k, 5 + i));
    EXPECT_NEAR(per_drive, cell(k, 1), 0.051) << "the peak is one drive's, row " << k;
    EXPECT_NEAR(cell(k, 9), 750.0 - cell(k, 1), 0.11) << "margin, row " << k;
  }
  // Switching from the panel reaches the RT, blended.
  panel->apply(0);
  ASSERT_TRUE(waitFor([&] { return connection_->setting("strategy") == 0.0; }, 1s));
  const std::string csv = ::testing::TempDir() + rt_->name() + "-comparison.csv";
  ASSERT_TRUE(panel->exportCsv(QString::fromStdString(csv)));
  EXPECT_NE(nacelle::testing::readFile(csv).find("min-inf,"), std::string::npos);
  screenshot(*window_, "nacelle-comparison");
}

TEST_F(MainWindowTest, EstopWorksWhileTheRecordDialogIsOpen) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  QAction* record = nullptr;
  for (QAction* a : window_->findChildren<QAction*>())
    if (a->text().contains("recording")) record = a;
  ASSERT_NE(record, nullptr);
  record->trigger();
  QWidget* dialog = nullptr;
  ASSERT_TRUE(waitFor(
      [&] {
        dialog = window_->findChild<QWidget*>("saveFileDialog");
        return dialog != nullptr && dialog->isVisible();
      },
      2s));
  // The E-STOP button of the window behind the dialog.
  QTest::mouseClick(window_->machinePanel()->estopButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 1s))
      << "the dialog swallowed the click";
  QTest::mouseClick(window_->machinePanel()->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kDisabled; }, 1s));
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  // Esc typed into the dialog itself.
  ASSERT_TRUE(dialog->isVisible());
  QPointer<QWidget> dialog_alive(dialog);
  QApplication::setActiveWindow(dialog);
  QTest::keyClick(dialog, Qt::Key_Escape);
  EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 1s))
      << "Esc in the dialog did not e-stop";
  if (dialog_alive) dialog->close();  // Esc cancels the dialog too, as it would anyway
}

TEST_F(MainWindowTest, AHungEventLoopStopsHeartbeatingAndTheWatchdogStopsTheMove) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  link::Command move = nacelle::testing::moveTo(1.3, -0.6, 0.2, 4.0);
  const link::Reply r = ask(*connection_, move, 2000ms);
  ASSERT_EQ(r.status, link::ReplyStatus::kAccepted) << r.text;
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kMoving; }, 1s));
  // The GUI thread hangs (a dialog's nested loop gone wrong, a slow export): no event for 0.8 s.
  std::this_thread::sleep_for(800ms);
  link::LinkMonitor monitor(rt_->name());
  const link::Status s = monitor.status();
  EXPECT_NE(s.state, link::MachineState::kMoving) << "the heartbeat thread kept the move alive";
  EXPECT_EQ(s.last_motion_result, 2u) << "stopped by the watchdog";
}

TEST_F(MainWindowTest, AnEstopClickReachesTheRtWhileAReplotIsSlow) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  // Every replot of the force plot now takes 300 ms.
  QObject::connect(window_->forcePlot()->plot(), &QCustomPlot::beforeReplot,
                   [] { std::this_thread::sleep_for(300ms); });
  window_->forcePlot()->replotNow();
  link::LinkMonitor monitor(rt_->name());
  const auto clicked = std::chrono::steady_clock::now();
  QTest::mouseClick(window_->machinePanel()->estopButton(), Qt::LeftButton);
  while (monitor.status().state != link::MachineState::kEstop &&
         std::chrono::steady_clock::now() - clicked < 1s)
    std::this_thread::sleep_for(1ms);
  const auto took = std::chrono::steady_clock::now() - clicked;
  EXPECT_EQ(monitor.status().state, link::MachineState::kEstop);
  EXPECT_LT(took, 100ms) << "the e-stop waited behind drawing";
}

TEST_F(MainWindowTest, TheMachinePanelCannotBeClosedOrFloatedAway) {
  QDockWidget* machine_dock = nullptr;
  for (QDockWidget* d : window_->findChildren<QDockWidget*>())
    if (d->widget() == window_->machinePanel()) machine_dock = d;
  ASSERT_NE(machine_dock, nullptr);
  EXPECT_FALSE(machine_dock->features() & QDockWidget::DockWidgetClosable);
  EXPECT_FALSE(machine_dock->features() & QDockWidget::DockWidgetFloatable);
  EXPECT_FALSE(machine_dock->toggleViewAction()->isEnabled());
  EXPECT_TRUE(machine_dock->isVisible());
}

TEST_F(MainWindowTest, KilledRtShowsLostAndDisablesTheControls) {
  QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  rt_->kill9();
  ASSERT_TRUE(waitFor([&] { return !connection_->connected(); }, 2s));
  EXPECT_EQ(window_->machinePanel()->stateText(), "RT LOST");
  EXPECT_FALSE(window_->machinePanel()->disableButton()->isEnabled());
  EXPECT_TRUE(window_->machinePanel()->estopButton()->isEnabled()) << "never greyed out";
  EXPECT_FALSE(window_->jogPanel()->isEnabled());
  EXPECT_FALSE(window_->robotPanel<TrajectoryPanel>()->isEnabled());
  screenshot(*window_, "nacelle-lost");
}

/// The View menu's action named `text` (the & of its mnemonic dropped), null if none.
QAction* viewAction(MainWindow& window, const QString& text) {
  for (QAction* menu : window.menuBar()->actions()) {
    if (menu->text().remove('&') != "View") continue;
    for (QAction* a : menu->menu()->actions()) {
      if (a->text().remove('&') == text) return a;
      if (a->menu() != nullptr)
        for (QAction* sub : a->menu()->actions())
          if (sub->text().remove('&') == text) return sub;
    }
  }
  return nullptr;
}

TEST_F(MainWindowTest, TheViewMenuShowsAndHidesEveryPanelAndResetsTheLayout) {
  MainWindow& window = *window_;
  for (QDockWidget* d : window.findChildren<QDockWidget*>()) {
    QAction* toggle = viewAction(window, d->windowTitle());
    ASSERT_NE(toggle, nullptr) << "no View entry for " << d->windowTitle().toStdString();
    EXPECT_TRUE(toggle->isCheckable());
    EXPECT_EQ(toggle->isChecked(), !d->isHidden()) << d->windowTitle().toStdString();
    EXPECT_EQ(toggle->isEnabled(), d->windowTitle() != "Machine")
        << "only the E-STOP's panel cannot be hidden";
  }
  QDockWidget* events = window.findChild<QDockWidget*>("Events");
  ASSERT_NE(events, nullptr);
  viewAction(window, "Events")->trigger();
  EXPECT_TRUE(events->isHidden());
  EXPECT_FALSE(viewAction(window, "Events")->isChecked());
  events->setFloating(true);
  viewAction(window, "Reset layout")->trigger();
  EXPECT_FALSE(events->isHidden());
  EXPECT_FALSE(events->isFloating()) << "back in its place";
  // The plot window: one checked, the one in use.
  EXPECT_TRUE(viewAction(window, "10 s")->isChecked());
  EXPECT_FALSE(viewAction(window, "2 s")->isChecked());
  viewAction(window, "2 s")->trigger();
  EXPECT_TRUE(viewAction(window, "2 s")->isChecked());
  EXPECT_FALSE(viewAction(window, "10 s")->isChecked());
  EXPECT_EQ(window.forcePlot()->window(), 2.0);
  QAction* pause = viewAction(window, "Pause plots");
  ASSERT_NE(pause, nullptr);
  pause->trigger();
  EXPECT_TRUE(pause->isChecked());
  EXPECT_TRUE(window.errorPlot()->paused());
  pause->trigger();
  EXPECT_FALSE(window.errorPlot()->paused());
}

TEST_F(MainWindowTest, HelpNamesTheVersionsAndTheShortcutsWithoutBlockingTheEstop) {
  MainWindow& window = *window_;
  const QString about = window.aboutText();
  EXPECT_TRUE(about.contains("Nacelle 0.")) << about.toStdString();
  EXPECT_TRUE(about.contains(QString("Qt %1").arg(qVersion()))) << about.toStdString();
  EXPECT_TRUE(about.contains(QString("ABI %1").arg(link::kAbiVersion))) << about.toStdString();
  EXPECT_TRUE(about.contains(QString("pid %1").arg(connection_->rtPid()))) << about.toStdString();
  QAction* shortcuts = nullptr;
  for (QAction* menu : window.menuBar()->actions())
    if (menu->text().remove('&') == "Help")
      for (QAction* a : menu->menu()->actions())
        if (a->text().remove('&') == "Keyboard shortcuts") shortcuts = a;
  ASSERT_NE(shortcuts, nullptr);
  shortcuts->trigger();
  auto* note = window.findChild<QMessageBox*>("helpNote");
  ASSERT_NE(note, nullptr);
  EXPECT_FALSE(note->isModal()) << "a modal note would block the E-STOP";
  EXPECT_TRUE(note->text().contains("E-STOP"));
  EXPECT_TRUE(note->text().contains("Ctrl + ← / →"));
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  QTest::mouseClick(window.machinePanel()->estopButton(), Qt::LeftButton);
  EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 1s))
      << "the E-STOP works with the note open";
}

TEST_F(MainWindowTest, PausedPlotsShareOneTimeAxisAndOneCursorWithEveryValue) {
  MainWindow& window = *window_;
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  window.robotPanel<TrajectoryPanel>()->runPreset(0);
  ASSERT_TRUE(replied(*connection_));
  EXPECT_EQ(window.robotPanel<TrajectoryPanel>()->lastMessage(), "running archi-paper");
  ASSERT_TRUE(waitFor([&] { return window.samplesShown() > 3000; }, 5s));
  // Once it has ended, the panel says so instead of "running".
  EXPECT_TRUE(waitFor(
      [&] { return window.robotPanel<TrajectoryPanel>()->lastMessage() == "archi-paper: done"; },
      5s))
      << window.robotPanel<TrajectoryPanel>()->lastMessage().toStdString();
  waitFor([] { return false; }, 300ms);
  window.setPlotsPaused(true);
  LivePlot* forces = window.forcePlot();
  LivePlot* errors = window.errorPlot();
  // Zoomed in one plot (as the wheel or a box does), all follow.
  forces->plot()->xAxis->setRange(-1.5, -0.5);
  for (LivePlot* p : window.plots()) {
    EXPECT_DOUBLE_EQ(p->plot()->xAxis->range().lower, -1.5);
    EXPECT_DOUBLE_EQ(p->plot()->xAxis->range().upper, -0.5);
    EXPECT_GT(p->pointCount(0), 10) << "the zoomed span is drawn from the kept columns";
  }
  // A cursor at one time shows there every channel's value, in every plot.
  QMouseEvent move(
      QEvent::MouseMove,
      QPointF(forces->plot()->xAxis->coordToPixel(-1.0), forces->plot()->axisRect()->center().y()),
      QPointF(), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(forces->plot(), &move);
  const QString force_text = forces->cursorText(), error_text = errors->cursorText();
  EXPECT_TRUE(force_text.contains("F1 ") && force_text.contains("F4 ")) << force_text.toStdString();
  EXPECT_TRUE(force_text.contains(" N")) << force_text.toStdString();
  EXPECT_TRUE(error_text.contains("θ ") && error_text.contains("deg")) << error_text.toStdString();
  EXPECT_TRUE(error_text.contains("x ") && error_text.contains("mm")) << error_text.toStdString();
  // The same time in both: the plots share the cursor, to the pixel.
  const double t = error_text.section('\n', 0, 0).section(' ', 1, 1).toDouble();
  EXPECT_NEAR(t, -1.0, 0.01) << error_text.toStdString();
  EXPECT_EQ(force_text.section('\n', 0, 0), error_text.section('\n', 0, 0));
  window.setPlotsPaused(false);
  EXPECT_TRUE(errors->cursorText().isEmpty()) << "live again: no cursor";
  EXPECT_DOUBLE_EQ(forces->plot()->xAxis->range().upper, 0.0);
}

TEST_F(MainWindowTest, PPausesThePlotsWhileATextFieldHasTheKeyboard) {
  MainWindow& window = *window_;
  QLineEdit* filter = nullptr;
  for (QLineEdit* e : window.findChildren<QLineEdit*>())
    if (e->placeholderText().startsWith("filter events")) filter = e;
  ASSERT_NE(filter, nullptr);
  QApplication::setActiveWindow(&window);
  filter->setFocus();
  QTest::keyClicks(filter, "ga");
  // A click on a plot takes the keyboard: P then pauses, and types nothing.
  QCustomPlot* forces = window.forcePlot()->plot();
  QTest::mouseClick(forces, Qt::LeftButton, Qt::NoModifier, forces->axisRect()->rect().center());
  EXPECT_FALSE(filter->hasFocus());
  QTest::keyClick(QApplication::focusWidget(), Qt::Key_P);
  EXPECT_TRUE(window.forcePlot()->paused());
  EXPECT_EQ(filter->text(), "ga");
  QTest::keyClick(QApplication::focusWidget(), Qt::Key_P);
  EXPECT_FALSE(window.forcePlot()->paused());
  // With the pointer over the plots, P is theirs even while the field keeps the keyboard.
  filter->setFocus();
  QCursor::setPos(forces->mapToGlobal(forces->axisRect()->rect().center()));
  QTest::keyClick(filter, Qt::Key_P);
  EXPECT_TRUE(window.forcePlot()->paused());
  EXPECT_EQ(filter->text(), "ga");
  // Elsewhere, the field types it.
  QCursor::setPos(filter->mapToGlobal(filter->rect().center()));
  QTest::keyClick(filter, Qt::Key_P);
  EXPECT_EQ(filter->text(), "gap");
  EXPECT_TRUE(window.forcePlot()->paused());
  window.setPlotsPaused(false);
}

TEST_F(MainWindowTest, AnIdleConsoleDoesNotReplotItsPlotsEveryFrame) {
  MainWindow& window = *window_;
  // Disabled, then enabled and holding: a robot at rest, every plot live.
  ASSERT_TRUE(waitFor([&] { return window.samplesShown() > 4000; }, 5s));
  const auto replots = [&] {
    std::uint64_t n = 0;
    for (LivePlot* p : window.plots()) n += p->replots();
    return n;
  };
  int frames = 0;
  QObject::connect(&window, &MainWindow::frameDrawn, [&] { ++frames; });
  const std::uint64_t before = replots();
  waitFor([&] { return frames >= 60; }, 4s);
  const auto plots = static_cast<std::uint64_t>(window.plots().size());
  // At most the rest rate (a frame in kRestFrames), not one replot per plot per frame.
  EXPECT_LE(replots() - before,
            plots * (static_cast<std::uint64_t>(frames) / LivePlot::kRestFrames + 1))
      << frames << " frames";
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  waitFor([] { return false; }, 1500ms);
  frames = 0;
  const std::uint64_t enabled = replots();
  waitFor([&] { return frames >= 60; }, 4s);
  EXPECT_LE(replots() - enabled,
            plots * (static_cast<std::uint64_t>(frames) / LivePlot::kRestFrames + 1))
      << frames << " frames, enabled at rest";
}

TEST_F(MainWindowTest, OneUnitPerAxisAndARestingSignalIsNotMagnified) {
  MainWindow& window = *window_;
  QCustomPlot* errors = window.errorPlot()->plot();
  EXPECT_EQ(errors->yAxis->label(), "mm");
  EXPECT_EQ(errors->yAxis2->label(), "deg");
  EXPECT_TRUE(errors->yAxis2->visible());
  EXPECT_EQ(errors->graph(2)->valueAxis(), errors->yAxis2) << "θ on its own axis";
  EXPECT_EQ(errors->graph(0)->valueAxis(), errors->yAxis);
  // Every axis title fits a 90-pixel plot: the unit alone, the title leads the legend.
  for (LivePlot* p : window.plots())
    EXPECT_LE(p->plot()->yAxis->label().size(), 5) << p->plot()->yAxis->label().toStdString();
  // At rest under min-2 the null-space projection is ~1e-9 N: drawn flat, with a note.
  ASSERT_EQ(connection_->setting("strategy"), 1.0);
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  ASSERT_TRUE(waitFor([&] { return window.samplesShown() > 2000; }, 5s));
  window.nullPlot()->replotNow();
  EXPECT_GE(window.nullPlot()->plot()->yAxis->range().size(), 20.0);
  EXPECT_TRUE(window.nullPlot()->note().contains("min-2"))
      << window.nullPlot()->note().toStdString();
  window.robotPanel<StrategyPanel>()->select(2);
  ASSERT_TRUE(waitFor([&] { return window.nullPlot()->note().isEmpty(); }, 2s))
      << "min-inf has a null-space part: no note";
}

TEST_F(MainWindowTest, AnOutOfRangeEntryIsRefusedWithItsRangeNeverClamped) {
  MainWindow& window = *window_;
  QDoubleSpinBox* preload = window.robotPanel<StrategyPanel>()->preloadBox();
  preload->setValue(400.0);
  EXPECT_EQ(preload->value(), 400.0) << "kept as typed";
  emit preload->editingFinished();
  EXPECT_TRUE(window.robotPanel<StrategyPanel>()->message().contains("outside"))
      << window.robotPanel<StrategyPanel>()->message().toStdString();
  EXPECT_TRUE(window.robotPanel<StrategyPanel>()->message().contains("300"));
  waitFor([] { return false; }, 100ms);
  EXPECT_EQ(connection_->setting("preload"), 0.0) << "nothing sent";
  preload->setValue(120.0);
  emit preload->editingFinished();
  EXPECT_TRUE(waitFor([&] { return connection_->setting("preload") == 120.0; }, 1s));
  EXPECT_TRUE(window.robotPanel<StrategyPanel>()->inUse().contains("120.0 N"))
      << window.robotPanel<StrategyPanel>()->inUse().toStdString();
}

TEST_F(MainWindowTest, JogPanelStepsBothWaysAndClearsARefusalOnceItIsNoLongerTrue) {
  MainWindow& window = *window_;
  JogPanel* jog = window.jogPanel();
  // Disabled: a press is refused for the state.
  jog->startJog(0, 1);
  ASSERT_TRUE(replied(*connection_));
  EXPECT_TRUE(jog->reason().contains("cannot jog while disabled")) << jog->reason().toStdString();
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  EXPECT_TRUE(waitFor([&] { return jog->reason().isEmpty(); }, 1s))
      << "stale: " << jog->reason().toStdString();
  auto* minus = jog->findChild<QPushButton*>("stepMinus0");
  ASSERT_NE(minus, nullptr) << "a step − beside the step +";
  ASSERT_NE(jog->findChild<QPushButton*>("stepPlus0"), nullptr);
  const double x = connection_->status().pose[0];
  QTest::mouseClick(minus, Qt::LeftButton);
  ASSERT_TRUE(waitFor(
      [&] {
        return state() == link::MachineState::kEnabled && connection_->status().pose[0] < x - 0.004;
      },
      3s))
      << jog->reason().toStdString();
  // The drive jogs say that they move the nacelle, once above them, and each in its tooltip.
  bool says = false, tip = false;
  for (QLabel* l : jog->findChildren<QLabel*>()) {
    says = says || (l->text().startsWith("drive jogs") && l->text().contains("nacelle"));
    tip = tip || (l->text() == "drive 1" && l->toolTip().contains("nacelle"));
  }
  EXPECT_TRUE(says);
  EXPECT_TRUE(tip);
}

TEST(MachinePanelLayout, NothingTheOperatorClicksMovesWhenARefusalAppears) {
  // Drive 4 rests 1 mm beyond its soft limit: Enable is refused, its reason and the
  // recovery button appear — under the E-STOP, not above the buttons.
  nacelle::testing::RtProcess rt(nacelle::testing::uniqueName("gui-layout"),
                                 {"--home", "1.4503,-0.6,0"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  RtConnection::Options options;
  options.name = QString::fromStdString(rt.name());
  options.attach_only = true;
  RtConnection connection(options);
  MainWindow window(connection, config::loadArchiModel(config::defaultRobotConfig("archi")));
  window.resize(1366, 768);
  window.show();
  connection.start();
  ASSERT_TRUE(waitFor([&] { return connection.connected(); }, 3s));
  waitFor([] { return false; }, 100ms);
  MachinePanel* panel = window.machinePanel();
  const auto where = [&] {
    std::vector<QRect> r;
    for (QWidget* w :
         {static_cast<QWidget*>(panel->enableButton()),
          static_cast<QWidget*>(panel->disableButton()),
          static_cast<QWidget*>(panel->resetButton()), static_cast<QWidget*>(panel->estopButton())})
      r.push_back(QRect(w->mapTo(&window, QPoint(0, 0)), w->size()));
    return r;
  };
  const std::vector<QRect> before = where();
  QTest::mouseClick(panel->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return panel->messageText().startsWith("refused"); }, 2s));
  auto* recovery = panel->findChild<QPushButton*>("enableRecovery");
  ASSERT_NE(recovery, nullptr);
  EXPECT_TRUE(recovery->isVisible());
  waitFor([] { return false; }, 100ms);
  EXPECT_EQ(where(), before) << "a button moved under the operator's pointer";
  // The refusal goes once no longer true: enabled in recovery.
  QTest::mouseClick(recovery, Qt::LeftButton);
  EXPECT_TRUE(waitFor([&] { return panel->messageText().isEmpty(); }, 2s))
      << panel->messageText().toStdString();
}

TEST(RtRestart, ANewRtClearsThePlotsItsClockStartsAgain) {
  const std::string name = nacelle::testing::uniqueName("gui-restart");
  auto rt = std::make_unique<nacelle::testing::RtProcess>(name);
  ASSERT_TRUE(rt->ready()) << rt->log();
  RtConnection::Options options;
  options.name = QString::fromStdString(name);
  options.attach_only = true;
  RtConnection connection(options);
  MainWindow window(connection, config::loadArchiModel(config::defaultRobotConfig("archi")));
  window.show();
  connection.start();
  ASSERT_TRUE(waitFor([&] { return connection.connected(); }, 3s));
  ASSERT_TRUE(waitFor([&] { return window.forcePlot()->sampleCount(0) > 4000; }, 5s));
  const qint64 first_pid = connection.rtPid();
  ASSERT_EQ(rt->stop(), 0);
  rt.reset();
  ASSERT_TRUE(waitFor([&] { return !connection.connected(); }, 3s));
  rt = std::make_unique<nacelle::testing::RtProcess>(name);
  ASSERT_TRUE(rt->ready()) << rt->log();
  ASSERT_TRUE(
      waitFor([&] { return connection.connected() && connection.rtPid() != first_pid; }, 5s));
  ASSERT_TRUE(waitFor([&] { return window.forcePlot()->sampleCount(0) > 100; }, 3s));
  // What the plot holds is the new RT's only: no more than it has run.
  EXPECT_LE(static_cast<double>(window.forcePlot()->sampleCount(0)),
            2000.0 * window.lastSample().time + 200.0);
  EXPECT_LT(window.lastSample().time, 3.0);
}

/// The DexTAR console against its own nacelle-rt --robot dextar, connected.
class DextarWindow : public testing::ConsoleFixture {
 protected:
  void SetUp() override { startDextarConsole({1500, 900}); }
};

TEST_F(DextarWindow, EditedFieldsAreNotOverwrittenUntilApplied) {
  MainWindow& window = *window_;
  RtConnection& connection = *connection_;
  DextarPanel* panel = window.robotPanel<DextarPanel>();
  // The operator types η1 = −2, moves on (the field loses focus), types η2 = 2: the 50 Hz
  // status, still (0, 0), must not undo the first while the second is typed.
  panel->etaBox(0)->setValue(-2.0);
  waitFor([] { return false; }, 200ms);
  EXPECT_EQ(panel->etaBox(0)->value(), -2.0) << "reverted by the status update";
  EXPECT_TRUE(panel->edited(panel->etaBox(0)));
  panel->etaBox(1)->setValue(2.0);
  waitFor([] { return false; }, 200ms);
  panel->applyOverconstraint();
  ASSERT_TRUE(replied(connection));
  ASSERT_EQ(panel->message(), "η: accepted");
  ASSERT_TRUE(waitFor([&] { return connection.setting("eta1") == -2.0; }, 1s));
  EXPECT_EQ(connection.setting("eta2"), 2.0);
  EXPECT_FALSE(panel->edited(panel->etaBox(0))) << "applied: it follows the RT again";
  // An edit of ε stays until applied too, and the RT's value stays visible beside it.
  panel->epsilonBox()->setValue(0.08);
  waitFor([] { return false; }, 200ms);
  EXPECT_EQ(panel->epsilonBox()->value(), 0.08);
  EXPECT_EQ(connection.setting("epsilon"), 0.05) << "not sent until applied";
}

TEST_F(DextarWindow, AnOutOfRangeEtaIsRefusedAndKeptAsTyped) {
  DextarPanel* panel = window_->robotPanel<DextarPanel>();
  panel->etaBox(0)->setValue(5.0);
  EXPECT_EQ(panel->etaBox(0)->value(), 5.0) << "not clamped to 4";
  panel->applyOverconstraint();
  EXPECT_EQ(connection_->pendingReplies(), 0u) << "refused before anything is sent";
  // "to", not "…": a range that wraps after "…" read as a cut text (issue 38).
  EXPECT_TRUE(panel->message().contains("η1 5 N·m is outside -4 to 4 N·m"))
      << panel->message().toStdString();
  EXPECT_FALSE(panel->message().contains("…")) << panel->message().toStdString();
  waitFor([] { return false; }, 100ms);
  EXPECT_EQ(connection_->setting("eta1"), 0.0) << "nothing sent";
  EXPECT_EQ(panel->etaBox(0)->value(), 5.0) << "still the operator's to fix";
}

TEST_F(DextarWindow, PlotsShowTenSecondsAndDeltaReadsAsAUnitlessLabel) {
  MainWindow& window = *window_;
  for (LivePlot* p : window.plots()) EXPECT_EQ(p->window(), 10.0);
  EXPECT_EQ(window.singularityPlot()->plot()->yAxis->label(), "δ, σ");
}

TEST_F(DextarWindow, CrossingFromTheConsoleFillsTheDextarPlots) {
  // The console against nacelle-rt --robot dextar: five-bar view, crossing panel, plots of
  // torques, joint errors, δ and σ.
  MainWindow& window = *window_;
  RtConnection& connection = *connection_;
  nacelle::testing::RtProcess& rt = *rt_;
  ASSERT_NE(window.robotPanel<DextarPanel>(), nullptr);
  EXPECT_EQ(window.robotPanel<TrajectoryPanel>(), nullptr);
  // Jog: x, y and the two motors; no θ, no drives 3-4.
  EXPECT_EQ(window.jogPanel()->button(2, 1), nullptr);
  EXPECT_EQ(window.jogPanel()->button(5, 1), nullptr);
  EXPECT_NE(window.jogPanel()->button(3, 1), nullptr);
  QTest::mouseClick(window.machinePanel()->enableButton(), Qt::LeftButton);
  ASSERT_TRUE(
      waitFor([&] { return connection.status().state == link::MachineState::kEnabled; }, 2s));
  const std::string csv = ::testing::TempDir() + rt.name() + "-dextar.csv";
  ASSERT_TRUE(window.startRecording(QString::fromStdString(csv)));
  window.robotPanel<DextarPanel>()->runCrossing();
  ASSERT_TRUE(replied(connection));
  ASSERT_EQ(window.robotPanel<DextarPanel>()->message(), "crossing: accepted");
  ASSERT_TRUE(
      waitFor([&] { return connection.status().state == link::MachineState::kMoving; }, 1s));
  // The view is seen in the other assembly mode, between the two crossings.
  EXPECT_TRUE(waitFor([&] { return window.lastValue("assembly_mode") < 0; }, 3s));
  ASSERT_TRUE(
      waitFor([&] { return connection.status().state == link::MachineState::kEnabled; }, 5s));
  waitFor([] { return false; }, 300ms);
  screenshot(window, "nacelle-dextar");
  const RecordingSummary recorded = window.stopRecording();
  EXPECT_EQ(recorded.missed, 0u);
  // The recording carries DexTAR's channels (two motors, not ARCHI's four drives), σ = 1 in
  // the singular zone included.
  const std::string text = nacelle::testing::readFile(csv);
  const std::string header = text.substr(0, text.find('\n'));
  EXPECT_NE(header.find(",torque1[N·m],torque2[N·m],torque_asked1[N·m],"), std::string::npos)
      << header;
  EXPECT_EQ(header.find(",q3"), std::string::npos) << header;
  const auto field = [](const std::string& row, std::size_t index) {
    std::size_t from = 0;
    for (std::size_t k = 0; k < index && from != std::string::npos; ++k)
      from = row.find(',', from) + 1;
    return row.substr(from, row.find(',', from) - from);
  };
  std::size_t sigma = 0;
  while (field(header, sigma) != "sigma" && sigma < 200) ++sigma;
  ASSERT_LT(sigma, 200u) << header;
  std::size_t zone_rows = 0;
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 1)) {
    const std::size_t end = text.find('\n', at + 1);
    if (end == std::string::npos) break;
    if (field(text.substr(at + 1, end - at - 1), sigma) == "1") ++zone_rows;
  }
  EXPECT_GT(zone_rows, 10u);
  EXPECT_EQ(connection.status().last_motion_result, 1u) << connection.status().fault;
  EXPECT_GT(window.singularityPlot()->sampleCount(1), 800u) << "σ over the whole crossing";
  EXPECT_GT(window.errorPlot()->sampleCount(0), 800u);
  EXPECT_EQ(window.samplesMissed(), 0u);
  window.robotPanel<DextarPanel>()->applyOverconstraint();  // η = 0 at rest: accepted
  ASSERT_TRUE(replied(connection));
  EXPECT_EQ(window.robotPanel<DextarPanel>()->message(), "η: accepted");
  EXPECT_EQ(rt.stop(), 0) << rt.log();
}

TEST(RtConnectionRobot, AConsoleForArchiRefusesADextarRt) {
  nacelle::testing::RtProcess rt(nacelle::testing::uniqueName("gui-mismatch"),
                                 {"--robot", "dextar"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  RtConnection::Options options;
  options.name = QString::fromStdString(rt.name());
  options.robot = "archi";
  options.attach_only = true;
  RtConnection connection(options);
  QStringList messages;
  QObject::connect(&connection, &RtConnection::message,
                   [&](const QString& text) { messages << text; });
  connection.start();
  waitFor([] { return false; }, 500ms);
  EXPECT_FALSE(connection.connected());
  EXPECT_TRUE(messages.join('\n').contains("runs DexTAR")) << messages.join('\n').toStdString();
  EXPECT_EQ(rt.stop(), 0) << rt.log();
}

}  // namespace
}  // namespace nacelle::ui
