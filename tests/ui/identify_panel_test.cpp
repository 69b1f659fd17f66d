// SPDX-License-Identifier: GPL-3.0-or-later
// The console's Identify panel, offscreen against a real nacelle-rt whose simulated robot has a
// truth of its own: Design previews the excitation, Run waits for an enabled robot, runs the
// excitation and the validation run, the table shows that truth recovered and the figure the
// validation run, Save writes a config nacelle-rt loads; an E-STOP during a second run ends it
// and leaves nothing to save. One test: the design, the consoles and the runs cost seconds.
#include <gtest/gtest.h>

#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <filesystem>
#include <fstream>

#include <qcustomplot.h>

#include "config/archi_config.hpp"
#include "model/identification_runner.hpp"
#include "panels/identify_panel.hpp"
#include "support/console_fixture.hpp"
#include "support/plant_truth_config.hpp"
#include "support/qt_wait.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;
using State = IdentificationRunner::State;

class IdentifyPanelTest : public testing::ConsoleFixture {
 protected:
  /// The console against a robot whose nacelle is 1.6 kg and whose drives each have their own
  /// friction; the panel set to one period of each run.
  void startWithTruth() {
    config_ = ::testing::TempDir() + nacelle::testing::uniqueName("identify-truth") + ".yaml";
    ASSERT_TRUE(nacelle::testing::writeConfigWithPlant(
        NACELLE_SOURCE_DIR, "archi",
        "  plant:\n"
        "    masses:\n"
        "      nacelle_mass: {value: 1.6, unit: kg, source: assumed}\n"
        "    friction:\n"
        "      coulomb: {value: [5.5, 6.8, 6.2, 5.0], unit: N, source: assumed}\n",
        config_));
    startConsole({"--config", config_});
    panel_ = window_->findChild<IdentifyPanel*>();
    ASSERT_NE(panel_, nullptr);
    for (QSpinBox* spin : panel_->findChildren<QSpinBox*>()) spin->setValue(1);
  }
  void TearDown() override {
    if (!config_.empty()) std::filesystem::remove(config_);
  }
  QPushButton* button(const QString& text) const {
    for (QPushButton* b : panel_->findChildren<QPushButton*>())
      if (b->text() == text) return b;
    return nullptr;
  }
  void design() {
    QTest::mouseClick(button("Design"), Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return panel_->runner().state() != State::kDesigning; }, 30s));
    ASSERT_EQ(panel_->runner().state(), State::kDesigned) << panel_->message().toStdString();
  }
  /// The identified value in the table's row whose parameter starts with `key`.
  double identified(const QString& key) const {
    QTableWidget* t = panel_->table();
    for (int r = 0; r < t->rowCount(); ++r)
      if (t->item(r, 0)->text().startsWith(key)) return t->item(r, 2)->text().toDouble();
    return -1.0;
  }

  std::string config_;
  IdentifyPanel* panel_ = nullptr;
};

TEST_F(IdentifyPanelTest, DesignsRunsAndShowsTheTruthRecoveredThenSavesALoadableConfig) {
  startWithTruth();
  design();
  EXPECT_NE(panel_->message().indexOf("condition number"), -1) << panel_->message().toStdString();
  EXPECT_EQ(panel_->figure()->graphCount(), 2) << "the designed path previewed";
  EXPECT_GT(panel_->figure()->graph(0)->dataCount(), 100);
  // Disabled: Run waits for the operator's enable.
  EXPECT_FALSE(button("Run")->isEnabled());
  enable();
  ASSERT_TRUE(waitFor([&] { return button("Run")->isEnabled(); }, 2s));
  QTest::mouseClick(button("Run"), Qt::LeftButton);
  ASSERT_EQ(panel_->runner().state(), State::kRunning) << panel_->message().toStdString();
  EXPECT_FALSE(button("Design")->isEnabled());
  EXPECT_TRUE(button("Abort")->isEnabled());
  ASSERT_TRUE(waitFor(
      [&] {
        const State s = panel_->runner().state();
        return s == State::kDone || s == State::kFailed;
      },
      60s));
  ASSERT_EQ(panel_->runner().state(), State::kDone) << panel_->message().toStdString();
  EXPECT_EQ(panel_->table()->rowCount(), 15)
      << "4 carriages, nacelle, inertia, arm, 4 + 4 frictions";
  EXPECT_NEAR(identified("nacelle_mass"), 1.6, 0.02 * 1.6);
  const double coulomb[4] = {5.5, 6.8, 6.2, 5.0};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(identified(QString("coulomb[%1]").arg(i + 1)), coulomb[i], 0.02 * coulomb[i]) << i;
  EXPECT_NE(panel_->table()->item(0, 4)->text(), "");
  // The validation run: measured and predicted.
  ASSERT_EQ(panel_->figure()->graphCount(), 2);
  EXPECT_GT(panel_->figure()->graph(1)->dataCount(), 100);
  EXPECT_TRUE(button("Save as robot config…")->isEnabled());
  const std::string out =
      ::testing::TempDir() + nacelle::testing::uniqueName("identified") + ".yaml";
  ASSERT_TRUE(panel_->saveTo(QString::fromStdString(out))) << panel_->message().toStdString();
  const config::ArchiConfig saved = config::loadArchiConfig(out);
  EXPECT_NEAR(saved.model.nacelle_mass, 1.6, 0.02 * 1.6);
  const std::string text = nacelle::testing::readFile(out);
  EXPECT_NE(text.find("source: identified"), std::string::npos);
  EXPECT_NE(text.find("nominal:"), std::string::npos);
  std::filesystem::path report = out;
  report.replace_extension(".report.json");
  EXPECT_TRUE(std::filesystem::exists(report));
  std::filesystem::remove(out);
  std::filesystem::remove(report);

  // Run again, and an E-STOP during it: the run ends saying so, the last result is gone (it is
  // not this run's) and nothing can be saved.
  QTest::mouseClick(button("Run"), Qt::LeftButton);
  ASSERT_EQ(panel_->runner().state(), State::kRunning) << panel_->message().toStdString();
  EXPECT_EQ(panel_->table()->rowCount(), 0) << "the previous result is not shown as this run's";
  EXPECT_FALSE(button("Save as robot config…")->isEnabled());
  ASSERT_TRUE(waitFor([&] { return panel_->message().contains("period 1"); }, 20s))
      << panel_->message().toStdString();
  ASSERT_TRUE(connection_->estop());
  ASSERT_TRUE(waitFor([&] { return panel_->runner().state() == State::kFailed; }, 3s))
      << panel_->message().toStdString();
  EXPECT_NE(panel_->message().indexOf("nothing identified"), -1) << panel_->message().toStdString();
  EXPECT_FALSE(button("Save as robot config…")->isEnabled());
  EXPECT_EQ(panel_->table()->rowCount(), 0);
  EXPECT_TRUE(waitFor([&] { return state() == link::MachineState::kEstop; }, 2s));
}

}  // namespace
}  // namespace nacelle::ui
