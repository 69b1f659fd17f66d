// SPDX-License-Identifier: GPL-3.0-or-later
// What the operator reads off the console, offscreen: the mechanism view's force gauges,
// faulted drive, goal preview and labels, drawn into an image and checked pixel by pixel; and
// the comparison export against a real nacelle-rt: refused before a comparison, then the
// measured table and the figure of the three runs, never replacing a file unasked.
// Its QFileDialogs write nothing of the operator's: main() (tests/support/offscreen_main.cpp)
// gives the process a HOME and XDG_CONFIG_HOME of its own.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QImage>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <optional>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "integration/rt_process.hpp"
#include "model/telemetry_model.hpp"
#include "panels/comparison_panel.hpp"
#include "robots/archi/archi_kinematics.hpp"
#include "support/commands.hpp"
#include "support/qt_wait.hpp"
#include "telemetry/comparison_report.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "view/archi_view.hpp"
#include "view/five_bar_view.hpp"

namespace nacelle::ui {
namespace {

using namespace std::chrono_literals;

archi::ArchiModel archiModel() {
  return config::loadArchiModel(config::defaultRobotConfig("archi"));
}

/// A record at `pose`, on target, drives where the pose puts them, applying `forces`.
telemetry::ArchiRecord sampleAt(const archi::ArchiModel& model, archi::Pose pose,
                                const std::array<double, 4>& forces) {
  telemetry::ArchiRecord s{};
  archi::DriveVector q;
  EXPECT_TRUE(archi::ArchiKinematics(model).inverse(pose, q));
  for (int i = 0; i < 4; ++i) {
    s.q[i] = q[i];
    s.applied[i] = forces[static_cast<std::size_t>(i)];
  }
  for (int j = 0; j < 3; ++j) s.x[j] = s.x_desired[j] = pose[j];
  return s;
}

QImage render(ArchiView& view, QSize size = {900, 560}) {
  view.resize(size);
  QImage image(size, QImage::Format_RGB32);
  view.render(&image);
  return image;
}

/// Saturated enough to be a bar's colour, not the grey of the track, its ticks or the text.
bool coloured(QRgb c) {
  const int r = qRed(c), g = qGreen(c), b = qBlue(c);
  return std::max({r, g, b}) - std::min({r, g, b}) > 60;
}

/// Pixels of the bar along the middle row of drive i's track: left and right of the centre.
std::pair<int, int> barPixels(const QImage& image, const ArchiView& view, int drive) {
  const QRectF track = view.forceTrack(drive);
  const int y = static_cast<int>(track.center().y());
  const double zero = track.center().x();
  int left = 0, right = 0;
  for (int x = static_cast<int>(track.left()); x <= static_cast<int>(track.right()); ++x)
    if (coloured(image.pixel(x, y))) (x < zero ? left : right) += 1;
  return {left, right};
}

bool near(QRgb c, QColor want, int tolerance) {
  return std::abs(qRed(c) - want.red()) <= tolerance &&
         std::abs(qGreen(c) - want.green()) <= tolerance &&
         std::abs(qBlue(c) - want.blue()) <= tolerance;
}

/// Pixels within `radius` of `centre` that are near `colour`.
int countNear(const QImage& image, QPointF centre, int radius, QColor colour, int tolerance) {
  int n = 0;
  for (int y = static_cast<int>(centre.y()) - radius; y <= static_cast<int>(centre.y()) + radius;
       ++y)
    for (int x = static_cast<int>(centre.x()) - radius; x <= static_cast<int>(centre.x()) + radius;
         ++x)
      if (image.rect().contains(x, y) && near(image.pixel(x, y), colour, tolerance)) ++n;
  return n;
}

bool red(QRgb c) {
  return qRed(c) > 200 && qGreen(c) < 110 && qBlue(c) < 100;
}

const archi::Pose kHome(1.1, -0.55, 0.5);
const std::array<double, 4> kForces = {120.0, -300.0, 600.0, 40.0};

TEST(ArchiView, ForceBarsAreReadableAtAHundredNewtonsAndProportional) {
  const archi::ArchiModel model = archiModel();
  ArchiView view(model);
  view.show(sampleAt(model, kHome, kForces), 1.0);
  const QImage image = render(view);
  for (int i = 0; i < 4; ++i) {
    const QRectF track = view.forceTrack(i);
    EXPECT_GE(track.width() / 2, 75.0) << "half a track is the whole 750 N limit, drive " << i;
    // The track shows where full scale is: not the view's background.
    EXPECT_NE(
        image.pixel(static_cast<int>(track.right()) - 3, static_cast<int>(track.center().y())),
        image.pixel(2, 2))
        << "drive " << i;
  }
  const auto [f1_left, f1_right] = barPixels(image, view, 0);
  const auto [f2_left, f2_right] = barPixels(image, view, 1);
  const auto [f3_left, f3_right] = barPixels(image, view, 2);
  EXPECT_GE(f1_right, 10) << "120 N must be seen";
  EXPECT_EQ(f1_left, 0) << "+120 N grows right of 0";
  EXPECT_GE(f2_left, 25);
  EXPECT_EQ(f2_right, 0) << "−300 N grows left of 0";
  EXPECT_NEAR(static_cast<double>(f3_right) / f1_right, 5.0, 0.6) << "600 N is 5 × 120 N";
  EXPECT_NEAR(static_cast<double>(f2_left) / f1_right, 2.5, 0.4) << "300 N is 2.5 × 120 N";
  EXPECT_NEAR(view.forceBar(0).width(), 120.0 / 750.0 * view.forceTrack(0).width() / 2, 0.5);
}

TEST(FiveBarView, TheSimulatedPlatformIsDrawnWhenItIsNotWhereTheEstimateIs) {
  // A compliant loop parts the controller's estimate (nominal forward kinematics) from the
  // simulation's platform: the view rings the true one, and only when they differ.
  const config::DextarConfig dextar =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  FiveBarView view(dextar.model, dextar.control.torque_limit);
  view.setConnected(true);
  const five_bar::Point c(0.0, 0.12);
  five_bar::Joints q;
  ASSERT_TRUE(five_bar::FiveBarKinematics(dextar.model).inverse(c, q));
  telemetry::DextarRecord s{};
  s.q[0] = q[0];
  s.q[1] = q[1];
  s.x[0] = s.x_desired[0] = c.x();
  s.x[1] = s.x_desired[1] = c.y();
  s.assembly_mode = 1;
  const auto ringPixels = [&](const five_bar::Point& truth, bool known) {
    s.x_true[0] = known ? truth.x() : std::nan("");
    s.x_true[1] = known ? truth.y() : std::nan("");
    view.show(s);
    view.resize(700, 500);
    QImage image(view.size(), QImage::Format_RGB32);
    view.render(&image);
    return countNear(image, view.pointOnScreen(truth), 9, FiveBarView::truthColour(), 40);
  };
  const five_bar::Point apart = c + five_bar::Point(0.0, -0.02);
  EXPECT_GT(ringPixels(apart, true), 10);
  EXPECT_EQ(ringPixels(apart, false), 0) << "a robot that does not know draws nothing";
  EXPECT_EQ(ringPixels(c + five_bar::Point(0.0, -1e-4), true), 0) << "0.1 mm: the same place";
}

TEST(ArchiView, TheFaultedDriveIsRedAndMarked) {
  const archi::ArchiModel model = archiModel();
  ArchiView view(model);
  view.show(sampleAt(model, kHome, kForces), 1.0);
  const QImage before = render(view);
  for (int i = 0; i < 4; ++i)
    EXPECT_FALSE(red(before.pixel(view.carriageAt(i).toPoint()))) << "no fault, drive " << i;
  view.setConnected(true);
  view.setFault(1u << 2, "drive 3 following error 12 mm");
  view.setGoalPreview(1.35, -0.65, 0.0);
  const QImage image = render(view);
  image.save(QString::fromStdString(::testing::TempDir()) + "archi_view.png");
  EXPECT_TRUE(red(image.pixel(view.carriageAt(2).toPoint()))) << "drive 3's carriage";
  // The ring around it, 13 px out.
  EXPECT_GT(countNear(image, view.carriageAt(2) + QPointF(0, 13), 2, ArchiView::faultColour(), 40),
            0);
  for (int i : {0, 1, 3})
    EXPECT_FALSE(red(image.pixel(view.carriageAt(i).toPoint()))) << "drive " << i + 1;
  view.setFault(0, QString());
  const QImage cleared = render(view);
  EXPECT_FALSE(red(cleared.pixel(view.carriageAt(2).toPoint()))) << "cleared";
}

TEST(ArchiView, TheGoalIsPreviewedUntilTheTargetIsThere) {
  const archi::ArchiModel model = archiModel();
  ArchiView view(model);
  view.show(sampleAt(model, kHome, {0, 0, 0, 0}), 1.0);
  const archi::Pose goal(1.35, -0.65, 0.0);
  render(view);  // lays the view out: screenPoint() is then valid
  const QPointF at = view.screenPoint(goal.x(), goal.y());
  const auto violet = [&](const QImage& image) {
    return countNear(image, at, 30, ArchiView::goalColour(), 50);
  };
  EXPECT_EQ(violet(render(view)), 0) << "no goal yet";
  view.setGoalPreview(goal.x(), goal.y(), goal.z());
  const QImage shown = render(view);
  EXPECT_TRUE(view.goalPreviewShown());
  EXPECT_GT(violet(shown), 40) << "a dotted outline and a cross at the goal";
  // The target reaches the goal (the move ran): nothing more to preview.
  view.show(sampleAt(model, goal, {0, 0, 0, 0}), 1.0);
  EXPECT_EQ(violet(render(view)), 0);
  EXPECT_FALSE(view.goalPreviewShown());
  view.show(sampleAt(model, kHome, {0, 0, 0, 0}), 2.0);
  EXPECT_GT(violet(render(view)), 40) << "away again: previewed again";
  view.clearGoalPreview();
  EXPECT_EQ(violet(render(view)), 0) << "cleared";
}

TEST(ArchiView, LabelsAndFiguresNeverOverlap) {
  const archi::ArchiModel model = archiModel();
  ArchiView view(model);
  // Carriages crowded: each side's pair within a few centimetres, the two sides' inner ends
  // close, the smallest view, a fault label and the goal's.
  telemetry::ArchiRecord s = sampleAt(model, kHome, kForces);
  const double q[4] = {0.93, 1.27, 0.95, 1.29};
  for (int i = 0; i < 4; ++i) s.q[i] = q[i];
  view.show(s, 1.0);
  view.setFault(1u << 0, "drive 1 over current");
  view.setGoalPreview(1.12, -0.2, 0.0);
  for (QSize size : {QSize(480, 300), QSize(900, 560)}) {
    const QImage image = render(view, size);
    const std::vector<QRectF> labels = view.labelRects();
    ASSERT_GE(labels.size(), 10u) << "workspace note, 4 gauges, 4 drive labels, goal";
    for (std::size_t a = 0; a < labels.size(); ++a) {
      EXPECT_TRUE(QRectF(image.rect()).contains(labels[a])) << "label " << a << " in view";
      for (std::size_t b = a + 1; b < labels.size(); ++b)
        EXPECT_FALSE(labels[a].intersects(labels[b]))
            << "labels " << a << " and " << b << " at " << size.width() << "×" << size.height();
    }
  }
}

TEST(ArchiView, ClearTraceForgetsThePathAndANewClockStartsOne) {
  const archi::ArchiModel model = archiModel();
  ArchiView view(model);
  for (int k = 0; k < 20; ++k)
    view.show(sampleAt(model, archi::Pose(1.0 + 0.01 * k, -0.55, 0.5), {}), 1.0 + 0.01 * k);
  EXPECT_EQ(view.traceLength(), 20u);
  view.clearTrace();
  EXPECT_EQ(view.traceLength(), 0u);
  for (int k = 0; k < 5; ++k) view.show(sampleAt(model, kHome, {}), 2.0 + 0.01 * k);
  view.show(sampleAt(model, kHome, {}), 0.001);  // a restarted nacelle-rt
  EXPECT_EQ(view.traceLength(), 1u);
}

// ---- comparison export, against a real nacelle-rt -------------------------------------

class ComparisonExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(folder_.isValid());
    rt_ = std::make_unique<testing::RtProcess>(testing::uniqueName("views"),
                                               std::vector<std::string>{"--home", home()});
    ASSERT_TRUE(rt_->ready()) << rt_->log();
    RtConnection::Options options;
    options.name = QString::fromStdString(rt_->name());
    options.attach_only = true;
    connection_ = std::make_unique<RtConnection>(options);
    telemetry_ = std::make_unique<TelemetryModel>(*connection_);
    panel_ = std::make_unique<ComparisonPanel>(*connection_, *telemetry_, archiModel());
    panel_->resize(900, 900);
    panel_->show();
    connection_->start();
    ASSERT_TRUE(wait([&] { return connection_->connected(); }, 3s));
  }

  /// Where the robot is when the test begins.
  virtual std::string home() const { return "1.1,-0.55,0.5"; }

  /// The figure of the comparison just done: each run as long as its move, from the lead-in
  /// before it to the trail after it, and every title whole.
  void expectEveryRunWhole(const QImage& figure) {
    const ComparisonRecording& recording = panel_->recording();
    const double move = recording.run(0).end - recording.run(0).begin;
    for (int k = 0; k < 3; ++k) {
      const ComparisonRecording::Run& r = recording.run(k);
      ASSERT_FALSE(r.samples.empty()) << "run " << k + 1;
      EXPECT_NEAR(r.end - r.begin, move, 0.01) << "run " << k + 1 << "'s move";
      EXPECT_LE(r.samples.front().time, r.begin - ComparisonRecording::kLeadIn + 0.005)
          << "run " << k + 1 << " from its lead-in";
      EXPECT_GE(r.samples.back().time, r.end + ComparisonRecording::kTrail - 0.005)
          << "run " << k + 1 << " to the end of its trail";
    }
    // Nothing drawn in the figure's last 16 pixel columns over the caption and the runs'
    // titles: the caption, cut at the right edge, reached them.
    int at_the_edge = 0;
    const QRgb background = figure.pixel(figure.width() - 1, figure.height() - 1);
    for (int y = 0; y < figure.height() / 8; ++y)
      for (int x = figure.width() - 16; x < figure.width(); ++x)
        at_the_edge += figure.pixel(x, y) != background;
    EXPECT_EQ(at_the_edge, 0) << "a title runs past the figure's right edge";
  }

  /// The window's part: the model drained once per GUI tick, the panel drawing from it.
  void pump() { telemetry_->drain(); }

  template <class Done>
  bool wait(Done done, std::chrono::milliseconds timeout) {
    return waitFor(
        [&] {
          pump();
          return done();
        },
        timeout);
  }

  QString file(const char* name) const { return folder_.filePath(name); }

  /// Export… → the dialog → `name`; returns once the dialog has taken it.
  void exportThroughTheDialog(const QString& name) {
    panel_->exportButton()->click();
    QFileDialog* dialog = nullptr;
    ASSERT_TRUE(wait(
        [&] {
          dialog = panel_->findChild<QFileDialog*>("saveFileDialog");
          return dialog != nullptr && dialog->isVisible();
        },
        2s));
    // What the operator types: selectFile() leaves a focused name field alone.
    auto* name_field = dialog->findChild<QLineEdit*>("fileNameEdit");
    ASSERT_NE(name_field, nullptr);
    name_field->setText(name);
    static_cast<QDialog*>(dialog)->accept();  // QFileDialog's own, protected there
  }

  /// The modeless "replace?" question, answered.
  void answerReplace(QMessageBox::StandardButton answer) {
    QMessageBox* question = nullptr;
    ASSERT_TRUE(wait(
        [&] {
          question = panel_->findChild<QMessageBox*>("replaceFileQuestion");
          return question != nullptr && question->isVisible();
        },
        2s));
    question->button(answer)->click();
    ASSERT_TRUE(wait(
        [&] { return panel_->findChild<QMessageBox*>("replaceFileQuestion") == nullptr; }, 2s));
  }

  QTemporaryDir folder_;
  std::unique_ptr<testing::RtProcess> rt_;
  std::unique_ptr<RtConnection> connection_;
  std::unique_ptr<TelemetryModel> telemetry_;
  std::unique_ptr<ComparisonPanel> panel_;
};

std::string read(const QString& path) {
  return testing::readFile(path.toStdString());
}

void write(const QString& path, const char* text) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(text);
}

TEST_F(ComparisonExportTest, NothingToExportBeforeAComparison) {
  EXPECT_FALSE(panel_->exportButton()->isEnabled());
  EXPECT_TRUE(panel_->exportButton()->toolTip().contains("nothing compared yet"));
  EXPECT_TRUE(panel_->comparedFigure().isNull());
  EXPECT_FALSE(panel_->exportTo(file("early.csv")));
  EXPECT_EQ(panel_->lastMessage(), "nothing compared yet: run Compare first");
  EXPECT_FALSE(QFileInfo::exists(file("early.csv")));
  EXPECT_FALSE(QFileInfo::exists(file("early.png")));
}

TEST_F(ComparisonExportTest, ExportsTheMeasuredTableAndTheFigureOfTheThreeRuns) {
  ASSERT_EQ(ask(*connection_, testing::command(link::CommandType::kEnable)).status,
            link::ReplyStatus::kAccepted);
  ASSERT_TRUE(
      wait([&] { return connection_->status().state == link::MachineState::kEnabled; }, 2s));
  const auto started = std::chrono::steady_clock::now();
  panel_->compare(1);
  ASSERT_TRUE(wait([&] { return !panel_->comparing(); }, 60s));
  const link::Status s = connection_->status();
  ASSERT_EQ(s.experiment.state, link::ExperimentState::kDone) << s.experiment.text;
  // What it measured, read back by the names of the segment's report table.
  const telemetry::ComparisonReport report =
      telemetry::ChannelReader<telemetry::ComparisonReport>(connection_->reportChannels())
          .read(s.experiment.values);
  std::printf("comparison took %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  EXPECT_TRUE(panel_->exportButton()->isEnabled());

  // The figure: its own size, not the panel's, a column per run holding the whole measured
  // move (400 ms at 2 kHz and a little around it), though the comparison outlasted the
  // overlays' 10 s window.
  const QImage figure = panel_->comparedFigure();
  ASSERT_FALSE(figure.isNull());
  figure.save(QString::fromStdString(::testing::TempDir()) + "comparison_figure.png");
  EXPECT_NE(figure.size(), panel_->size());
  const int column = figure.width() / 3;
  for (int k = 0; k < 3; ++k) {
    // The move's 800 samples and most of the 0.2 s before and 0.3 s after.
    EXPECT_GE(panel_->recordedSamples(k), 1200u) << "run " << k + 1;
    // The move's forces draw curves over much of the force plot's height; at rest they would
    // be flat lines, a few rows.
    int rows = 0;
    for (int y = figure.height() / 10; y < figure.height() / 2; ++y) {
      bool any = false;
      for (int x = k * column + column / 5; x < (k + 1) * column - 10 && !any; ++x)
        any = coloured(figure.pixel(x, y));
      rows += any;
    }
    EXPECT_GT(rows, 60) << "run " << k + 1 << "'s column";
  }
  expectEveryRunWhole(figure);

  const QString csv = file("comparison.csv");
  ASSERT_TRUE(panel_->exportTo(csv));
  EXPECT_EQ(panel_->lastMessage(), QString("exported comparison.csv and comparison.png in %1")
                                       .arg(QDir::toNativeSeparators(folder_.path())));
  const QStringList rows = QString::fromStdString(read(csv)).split('\n', Qt::SkipEmptyParts);
  ASSERT_EQ(rows.size(), 4);
  EXPECT_TRUE(rows[0].startsWith("strategy,peak |F| (N)")) << rows[0].toStdString();
  const char* names[3] = {"two-arm", "min-2", "min-inf"};
  for (int k = 0; k < 3; ++k) {
    const QStringList cells = rows[k + 1].split(',');
    ASSERT_EQ(cells.size(), 12) << rows[k + 1].toStdString();
    EXPECT_EQ(cells[0], names[k]);
    EXPECT_NEAR(cells[1].toDouble(), report.runs[k].peak_force, 0.05) << names[k];
    EXPECT_GT(cells[1].toDouble(), 50.0) << "a real move's forces, " << names[k];
    EXPECT_NEAR(cells[4].toDouble(), report.runs[k].rms_force, 0.05) << names[k];
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(cells[5 + i].toDouble(), report.runs[k].peak_force_per_drive[i], 0.05)
          << names[k] << " F" << i + 1;
  }
  const QImage png(file("comparison.png"));
  ASSERT_FALSE(png.isNull());
  EXPECT_EQ(png.size(), figure.size());
  EXPECT_EQ(png.convertToFormat(QImage::Format_RGB32), figure.convertToFormat(QImage::Format_RGB32))
      << "the figure of the compared move, not the panel now";

  // An existing table is replaced only when the operator says so.
  write(file("kept.csv"), "old\n");
  exportThroughTheDialog(file("kept.csv"));
  answerReplace(QMessageBox::No);
  EXPECT_EQ(read(file("kept.csv")), "old\n");
  EXPECT_FALSE(QFileInfo::exists(file("kept.png")));
  exportThroughTheDialog(file("kept.csv"));
  answerReplace(QMessageBox::Yes);
  ASSERT_TRUE(wait([&] { return panel_->lastMessage().startsWith("exported kept.csv"); }, 2s))
      << panel_->lastMessage().toStdString();
  EXPECT_NE(read(file("kept.csv")).find("min-inf,"), std::string::npos);
  EXPECT_TRUE(QFileInfo::exists(file("kept.png")));

  // A figure already there beside a new table: asked about too.
  write(file("lone.png"), "not a figure");
  exportThroughTheDialog(file("lone.csv"));
  answerReplace(QMessageBox::No);
  EXPECT_EQ(panel_->lastMessage(), "export cancelled: lone.png kept");
  EXPECT_EQ(read(file("lone.png")), "not a figure");
  EXPECT_FALSE(QFileInfo::exists(file("lone.csv")));

  // A folder that is not there: said so.
  EXPECT_FALSE(panel_->exportTo(file("missing/x.csv")));
  EXPECT_TRUE(panel_->lastMessage().startsWith("export failed: "))
      << panel_->lastMessage().toStdString();
}

// The case: Compare on the paper's move with the robot away from its start, at
// (1.35, −0.65, 0); the exported figure cut run 3 (min-inf) at ~0.39 s of its 0.7 s and its
// title at the right edge.
class ComparisonFromAsideTest : public ComparisonExportTest {
 protected:
  std::string home() const override { return "1.35,-0.65,0"; }
};

TEST_F(ComparisonFromAsideTest, TheExportedFigureHoldsEveryRunWhole) {
  ASSERT_EQ(ask(*connection_, testing::command(link::CommandType::kEnable)).status,
            link::ReplyStatus::kAccepted);
  ASSERT_TRUE(
      wait([&] { return connection_->status().state == link::MachineState::kEnabled; }, 2s));
  panel_->compare(0);
  ASSERT_TRUE(wait([&] { return !panel_->comparing(); }, 60s));
  ASSERT_EQ(connection_->status().experiment.state, link::ExperimentState::kDone)
      << connection_->status().experiment.text;
  ASSERT_TRUE(panel_->exportTo(file("aside.csv")));
  const QImage png(file("aside.png"));
  ASSERT_FALSE(png.isNull());
  png.save(QString::fromStdString(::testing::TempDir()) + "comparison_aside.png");
  expectEveryRunWhole(png);
}

}  // namespace
}  // namespace nacelle::ui
