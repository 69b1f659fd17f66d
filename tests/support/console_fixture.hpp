// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The ARCHI (or DexTAR) console offscreen against its own real nacelle-rt, at the size of a small
// screen unless told otherwise (and on a given screen, for a test that has several); what the
// console tests share. GUI thread.

#include <gtest/gtest.h>

#include <QScreen>
#include <QTest>
#include <QWidget>
#include <QWindow>
#include <memory>
#include <string>
#include <vector>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "integration/rt_process.hpp"
#include "panels/machine_panel.hpp"
#include "support/qt_wait.hpp"
#include "window/main_window.hpp"

namespace nacelle::ui::testing {

using namespace std::chrono_literals;

class ConsoleFixture : public ::testing::Test {
 protected:
  /// Starts nacelle-rt with `rt_args` and the console at `size`, connected; on `screen` (its
  /// top left corner) if one is given.
  void startConsole(const std::vector<std::string>& rt_args = {}, QSize size = {1366, 768},
                    QScreen* screen = nullptr) {
    start("archi", rt_args, size, screen, [](RtConnection& connection) {
      return std::make_unique<MainWindow>(
          connection, config::loadArchiModel(config::defaultRobotConfig("archi")));
    });
  }

  /// The DexTAR console against nacelle-rt --robot dextar and `rt_args`, connected; with its
  /// Program tab when `with_programs` (the window is given the identified model).
  void startDextarConsole(QSize size = {1366, 768}, bool with_programs = false,
                          const std::vector<std::string>& rt_args = {}) {
    dextar_ = config::loadDextarConfig(config::defaultRobotConfig("dextar"));
    std::vector<std::string> args = {"--robot", "dextar"};
    args.insert(args.end(), rt_args.begin(), rt_args.end());
    start("dextar", args, size, nullptr, [&](RtConnection& connection) {
      return std::make_unique<MainWindow>(connection, dextar_.model, dextar_.control.torque_limit,
                                          nullptr, with_programs ? &dextar_.control : nullptr);
    });
  }

  link::MachineState state() const { return connection_->status().state; }

  void enable() {
    QTest::mouseClick(window_->machinePanel()->enableButton(), Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return state() == link::MachineState::kEnabled; }, 2s));
  }

  /// Where `w`'s centre is in the window, as the window system would address a click.
  QPoint inWindow(const QWidget* w) const { return w->mapTo(window_.get(), w->rect().center()); }
  QWindow* windowHandle() const { return window_->windowHandle(); }

  /// A press and a release as the window system delivers them: to the window at `at`, where
  /// Qt gives them to whatever is there then (an open pop-up first).
  void pressAt(QPoint at) { QTest::mousePress(windowHandle(), Qt::LeftButton, {}, at); }
  void releaseAt(QPoint at) { QTest::mouseRelease(windowHandle(), Qt::LeftButton, {}, at); }

  std::unique_ptr<nacelle::testing::RtProcess> rt_;
  std::unique_ptr<RtConnection> connection_;
  std::unique_ptr<MainWindow> window_;
  config::DextarConfig dextar_;  ///< the DexTAR console's config (it keeps a pointer into it)

 private:
  template <class MakeWindow>
  void start(const char* robot, const std::vector<std::string>& rt_args, QSize size,
             QScreen* screen, MakeWindow make_window) {
    rt_ = std::make_unique<nacelle::testing::RtProcess>(nacelle::testing::uniqueName("console"),
                                                        rt_args);
    ASSERT_TRUE(rt_->ready()) << rt_->log();
    RtConnection::Options options;
    options.name = QString::fromStdString(rt_->name());
    options.robot = robot;
    options.attach_only = true;
    connection_ = std::make_unique<RtConnection>(options);
    window_ = make_window(*connection_);
    if (screen != nullptr) {
      window_->setScreen(screen);
      window_->move(screen->availableGeometry().topLeft());
    }
    window_->resize(size);
    window_->show();
    connection_->start();
    ASSERT_TRUE(waitFor([&] { return connection_->connected(); }, 3s));
  }
};

}  // namespace nacelle::ui::testing
