// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/comparison_panel.hpp"

#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImageWriter>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollBar>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <vector>

#include <qcustomplot.h>
#include "connection/rt_connection.hpp"
#include "link/command_names.hpp"
#include "model/telemetry_model.hpp"
#include "plots/comparison_figure.hpp"
#include "plots/live_plot.hpp"
#include "plots/strategy_style.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "trajectory/archi_paper_move.hpp"
#include "widgets/message_line.hpp"
#include "widgets/table_csv.hpp"
#include "window/save_dialog.hpp"

namespace nacelle::ui {
namespace {

const double* const kPaperPeak = trajectory::kArchiPaperPeakForce;
const char* kPresetNames[2] = {"the paper's 400 ms move", "its return"};
const char* kPresetFiles[2] = {"archi-paper", "archi-paper-return"};
const QString kNothingCompared = QStringLiteral("nothing compared yet: run Compare first");

/// The figure's file beside the table's: the same name, .png for .csv.
QString figureFile(const QString& csv_file) {
  return (csv_file.endsWith(".csv", Qt::CaseInsensitive) ? csv_file.chopped(4) : csv_file) + ".png";
}

QTableWidget* makeTable(QWidget* parent, const QStringList& columns, int rows) {
  auto* t = new QTableWidget(rows, static_cast<int>(columns.size()), parent);
  t->setHorizontalHeaderLabels(columns);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  // Every row in view: the header, the rows and the horizontal bar the twelve columns bring
  // at 1366 × 768 (a guessed 26 px a row showed 2 of 3 measured rows, and cut the live table's
  // third in half).
  t->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  const int height = t->horizontalHeader()->sizeHint().height() + 2 * t->frameWidth() +
                     t->horizontalScrollBar()->sizeHint().height() +
                     rows * t->verticalHeader()->defaultSectionSize();
  t->setMinimumHeight(height);
  t->setMaximumHeight(height);
  return t;
}

void set(QTableWidget* t, int row, int column, const QString& text) {
  auto* item = t->item(row, column);
  if (item == nullptr) {
    item = new QTableWidgetItem;
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    t->setItem(row, column, item);
  }
  item->setText(text);
}

}  // namespace

ComparisonPanel::ComparisonPanel(RtConnection& rt, TelemetryModel& telemetry,
                                 const archi::ArchiModel& model, QWidget* parent)
    : QWidget(parent),
      rt_(rt),
      telemetry_(telemetry),
      force_limit_(archi::maxDriveForce(model)),
      record_(telemetry) {
  makeOverlays();
  // The columns onFrame() fills, in its order (the measured table's, less the errors).
  live_ = makeTable(this,
                    {"strategy", "peak |F| (N)", "vs min-2", "paper (N)", "RMS (N)", "F1", "F2",
                     "F3", "F4", QString("margin to %1 N").arg(force_limit_, 0, 'f', 0)},
                    3);
  live_->setToolTip(
      "From the telemetry: every strategy on the same wrench, over the plot window "
      "or over the current move");
  span_ = new QComboBox(this);
  span_->addItems({"over the plot window", "over the current move"});
  connect(span_, &QComboBox::currentIndexChanged, this,
          [this](int i) { setOverCurrentMove(i == 1); });
  auto* apply_row = new QHBoxLayout;
  apply_row->addWidget(new QLabel("apply:", this));
  for (int k = 0; k < 3; ++k) {
    auto* b = new QPushButton(strategyText(k), this);
    b->setToolTip(QString("Switch to %1 with a 50 ms blend; the overlay shows the switch")
                      .arg(strategyText(k)));
    connect(b, &QPushButton::clicked, this, [this, k] { apply(k); });
    apply_row->addWidget(b);
  }
  measured_ = makeTable(this,
                        {"strategy", "peak |F| (N)", "vs min-2", "paper (N)", "RMS (N)", "F1", "F2",
                         "F3", "F4", "err xy (mm)", "err θ (°)", "margin (N)"},
                        3);
  measured_->setToolTip("Measured on nacelle-rt, each strategy driving the move in turn");
  preset_ = new QComboBox(this);
  preset_->addItems({kPresetNames[0], kPresetNames[1]});
  compare_ = new QPushButton("Compare on this move", this);
  compare_->setToolTip(
      "nacelle-rt runs the move once per strategy, back to the start between runs");
  export_ = new QPushButton("Export…", this);
  // Nothing to export until a comparison has measured something (the tooltip says so).
  export_->setEnabled(false);
  export_->setToolTip(kNothingCompared);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 3);
  progress_->setFormat("run %v of 3");
  message_ = new MessageLine(2, this);
  auto* controls = new QHBoxLayout;
  controls->addWidget(preset_);
  controls->addWidget(compare_);
  controls->addWidget(progress_);
  controls->addWidget(export_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(overlay_, 3);
  layout->addWidget(null_overlay_, 2);
  auto* live_row = new QHBoxLayout;
  live_row->addWidget(new QLabel("Live", this));
  live_row->addWidget(span_);
  live_row->addStretch(1);
  layout->addLayout(live_row);
  layout->addWidget(live_);
  layout->addLayout(apply_row);
  layout->addLayout(controls);
  layout->addWidget(new QLabel("Measured on nacelle-rt:", this));
  layout->addWidget(measured_);
  layout->addWidget(message_);
  for (int k = 0; k < 3; ++k) {
    set(live_, k, 0, strategyText(k));
    set(live_, k, 3, QString::number(kPaperPeak[k], 'f', 0));
    set(measured_, k, 0, strategyText(k));
    set(measured_, k, 3, QString::number(kPaperPeak[k], 'f', 0));
  }
  connect(compare_, &QPushButton::clicked, this, [this] { compare(preset_->currentIndex()); });
  connect(export_, &QPushButton::clicked, this, &ComparisonPanel::askExport);
  connect(&rt_, &RtConnection::statusUpdated, this, &ComparisonPanel::onStatus);
  connect(&telemetry_, &TelemetryModel::frameReady, this, &ComparisonPanel::onFrame);
  connect(&telemetry_, &TelemetryModel::cleared, this, &ComparisonPanel::clearLive);
  connect(&rt_, &RtConnection::connectionChanged, this, [this](bool connected) {
    if (!connected) abandonComparison("comparison lost: nacelle-rt went away");
  });
  overlay_->setMinimumSpan(20.0);
  null_overlay_->setMinimumSpan(20.0);
  // The live table's span is the overlay's window from the first sample on (each frame
  // follows a change of it).
  strategy_window_.setSpan(overlay_->window());
}

void ComparisonPanel::makeOverlays() {
  // A line per strategy and drive, "min-2 F3": one colour per strategy, drives light to dark.
  const auto lines = [](const char* symbol) {
    std::vector<LivePlot::Channel> channels;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 4; ++i)
        channels.push_back(
            {QString("%1 %2%3").arg(strategyText(k), QString::fromLatin1(symbol)).arg(i + 1),
             kStrategyColour[k].darker(100 + 25 * i)});
    return channels;
  };
  overlay_ = new LivePlot("forces of every strategy", "N", lines("F"), this);
  null_overlay_ = new LivePlot("null-space projection of every strategy", "N", lines("n"), this);
  null_overlay_->setToolTip(
      "What each strategy's forces do that moves nothing (min-2 has none); one colour per "
      "strategy, drives 1 to 4 from light to dark");
  overlay_->setToolTip(
      "Drive forces of all three strategies computed on the same state every cycle; "
      "the applied strategy is drawn thicker; drives 1 to 4 from light to dark");
  // Twelve legend entries did not fit the plot's width: one per strategy, its colour.
  for (LivePlot* plot : {overlay_, null_overlay_})
    for (int k = 0; k < 3; ++k) {
      for (int i = 1; i < 4; ++i) plot->plot()->graph(4 * k + i)->removeFromLegend();
      plot->plot()->graph(4 * k)->setName(strategyText(k));
    }
  overlay_->setTimeAxisTitleVisible(false);  // the null-space plot under it carries it
  // Their legends take two lines (a title and three strategies beside the PAUSED badge's
  // room): at LivePlot's 90 px the null-space plot's data were 12 px high, no room for three
  // value ticks. The panel scrolls at 1366 × 768 rather than squeeze them.
  overlay_->setMinimumHeight(120);
  null_overlay_->setMinimumHeight(130);
}

void ComparisonPanel::askExport() {
  if (figure_.isNull()) {
    message_->setText(kNothingCompared);
    return;
  }
  const QString folder = export_folder_.isEmpty() ? QDir::currentPath() : export_folder_;
  const QString suggested = QDir(folder).filePath(
      QString("nacelle-comparison-%1.csv").arg(kPresetFiles[compared_preset_]));
  askSaveFile(this, "Export the comparison (table as CSV, figure as PNG beside it)", suggested,
              "CSV table (*.csv)", [this](const QString& file) { exportChosen(file); });
}

void ComparisonPanel::onFrame() {
  const std::vector<link::TelemetrySample>& batch = telemetry_.batch();
  for (std::size_t n = 0; n < batch.size(); ++n) {
    const link::TelemetrySample& s = batch[n];
    if (telemetry_.gapBefore(n))
      for (LivePlot* plot : {overlay_, null_overlay_}) plot->appendGap(s.time);
    const telemetry::ArchiRecord r = record_.read(s);
    overlay_->append(s.time, &r.strategy_forces[0][0]);
    null_overlay_->append(s.time, &r.strategy_null[0][0]);
    strategy_window_.add(s.state, s.time, r);
    if (comparing_) recording_.add(r, s.time);
    newest_ = s.time;
  }
  if (finishing_ &&
      (recording_.complete() || newest_ > done_at_ + ComparisonRecording::kTrail + kTrailWait))
    finishComparison();
  StrategyWindow& window = strategy_window_;
  window.setSpan(overlay_->window());
  const auto applied = static_cast<int>(window.applied());
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i) {
      const double width = applied == k ? 2.5 : 1.0;
      overlay_->setChannelWidth(4 * k + i, width);
      null_overlay_->setChannelWidth(4 * k + i, width);
    }
  overlay_->endBatch();
  null_overlay_->endBatch();
  // The table is for eyes: none while its tab is hidden (its window keeps the samples).
  if (window.empty() || !isVisible() || live_->viewport()->visibleRegion().isEmpty()) return;
  const StrategyWindow::Figures f = window.figures();
  for (int k = 0; k < 3; ++k) {
    set(live_, k, 0, strategyText(k) + (applied == k ? "  (applied)" : ""));
    set(live_, k, 1, QString::number(f.peak[k], 'f', 1));
    set(live_, k, 2,
        k == 1 || f.peak[1] <= 0
            ? QString("ref")
            : QString("%1 %").arg(100.0 * (f.peak[k] / f.peak[1] - 1.0), 0, 'f', 1));
    set(live_, k, 4, QString::number(f.rms[k], 'f', 1));
    for (int i = 0; i < 4; ++i) set(live_, k, 5 + i, QString::number(f.per_drive[k][i], 'f', 1));
    set(live_, k, 9, QString::number(force_limit_ - f.peak[k], 'f', 1));
  }
}

void ComparisonPanel::apply(int strategy) {
  const link::Command c =
      link::settingsCommand({{"strategy", static_cast<double>(strategy)}}, 0.05);
  rt_.send(c, this, [this, strategy](const link::Reply& r) {
    message_->setText(r.status == link::ReplyStatus::kAccepted
                          ? QString("applied %1 (50 ms blend)").arg(strategyText(strategy))
                          : QString("refused: %1").arg(r.text));
  });
}

void ComparisonPanel::setOverCurrentMove(bool over_move) {
  strategy_window_.setOverCurrentMove(over_move);
}

void ComparisonPanel::clearLive() {
  strategy_window_.clear();
  overlay_->clear();
  null_overlay_->clear();
  abandonComparison("comparison lost: nacelle-rt restarted");
}

void ComparisonPanel::abandonComparison(const QString& why) {
  if (!comparing_) return;
  // Measured already: the figure of what was recorded.
  if (finishing_) return finishComparison();
  comparing_ = false;
  message_->setText(why);
}

void ComparisonPanel::compare(int preset) {
  const link::Command c = link::experimentCommand(
      "strategy-comparison", preset == 1 ? "archi-paper-return" : "archi-paper");
  // Recording from the request on: the first samples may be read before the reply is.
  comparing_ = true;
  finishing_ = false;
  comparison_id_ = 0;
  compared_preset_ = std::clamp(preset, 0, 1);
  recording_.clear();
  progress_->setValue(0);
  message_->setText("comparing: each strategy drives the move in turn");
  rt_.send(
      c, this,
      [this](const link::Reply& r) {
        if (r.status == link::ReplyStatus::kAccepted) {
          comparison_id_ = r.command_id;
          return;
        }
        comparing_ = false;
        message_->setText(QString("refused: %1").arg(r.text));
      },
      2000);
}

void ComparisonPanel::onStatus() {
  const link::Status& s = rt_.status();
  // The margins are to the limit of the config nacelle-rt runs, which an attached console's
  // model need not share.
  if (rt_.connected() && s.drive_limit > 0.0 && s.drive_limit != force_limit_) {
    force_limit_ = s.drive_limit;
    live_->horizontalHeaderItem(9)->setText(QString("margin to %1 N").arg(force_limit_, 0, 'f', 0));
  }
  compare_->setEnabled(!comparing_ && s.state == link::MachineState::kEnabled);
  if (!comparing_ || s.experiment.id != comparison_id_) return;
  progress_->setValue(static_cast<int>(s.experiment.steps_done));
  if (s.experiment.state == link::ExperimentState::kDone) {
    if (finishing_) return;
    // The table now; the figure once the last run's trail has come in the telemetry, which
    // trails the status (onFrame).
    finishing_ = true;
    done_report_ = telemetry::ChannelReader<telemetry::ComparisonReport>(rt_.reportChannels())
                       .read(s.experiment.values);
    done_at_ = newest_;
    fillMeasured(done_report_);
    message_->setText("done: measured on nacelle-rt; drawing the figure of the three runs");
  } else if (s.experiment.state == link::ExperimentState::kFailed) {
    comparing_ = false;
    message_->setText(QString("comparison stopped: %1").arg(s.experiment.text));
  }
}

void ComparisonPanel::fillMeasured(const telemetry::ComparisonReport& report) {
  const double reference = report.runs[1].peak_force;
  for (int k = 0; k < 3; ++k) {
    const telemetry::ComparisonRun& r = report.runs[k];
    set(measured_, k, 1, QString::number(r.peak_force, 'f', 1));
    set(measured_, k, 2,
        k == 1 ? QString("ref")
               : QString("%1 %").arg(100.0 * (r.peak_force / reference - 1.0), 0, 'f', 1));
    set(measured_, k, 4, QString::number(r.rms_force, 'f', 1));
    for (int i = 0; i < 4; ++i)
      set(measured_, k, 5 + i, QString::number(r.peak_force_per_drive[i], 'f', 1));
    set(measured_, k, 9, QString::number(r.max_error_xy_mm, 'f', 3));
    set(measured_, k, 10, QString::number(r.max_error_theta_deg, 'f', 3));
    set(measured_, k, 11, QString::number(force_limit_ - r.peak_force, 'f', 1));
  }
}

void ComparisonPanel::finishComparison() {
  comparing_ = false;
  finishing_ = false;
  takeFigure(done_report_);
  message_->setText(
      "done: measured on nacelle-rt; the robot is back at its start. Export saves the table "
      "and the figure of the three runs");
}

void ComparisonPanel::takeFigure(const telemetry::ComparisonReport& report) {
  figure_ = drawComparisonFigure(recording_, report, kPresetNames[compared_preset_], font());
  export_->setEnabled(true);
  export_->setToolTip(
      "Save the measured table as CSV and the figure of the three runs as PNG beside it (same "
      "name); an existing file is replaced only if you agree");
}

std::size_t ComparisonPanel::recordedSamples(int run) const {
  return recording_.run(run).samples.size();
}

QString ComparisonPanel::lastMessage() const {
  return message_->text();
}

void ComparisonPanel::exportChosen(const QString& csv_file) {
  const QString png = figureFile(csv_file);
  // The dialog asked about the table's file. The figure's is asked about here, unless the
  // table's existed: then the operator has just agreed to replace an earlier export's pair.
  if (!QFileInfo::exists(png) || QFileInfo::exists(csv_file)) {
    exportTo(csv_file);
    return;
  }
  askReplace(this, png, [this, csv_file, png](bool yes) {
    if (yes)
      exportTo(csv_file);
    else
      message_->setText(QString("export cancelled: %1 kept").arg(QFileInfo(png).fileName()));
  });
}

bool ComparisonPanel::exportTo(const QString& csv_file) {
  if (figure_.isNull()) {
    message_->setText(kNothingCompared);
    return false;
  }
  const QString png = figureFile(csv_file);
  QString why;
  if (!writeTableCsv(*measured_, csv_file, why)) {
    message_->setText("export failed: " + why);
    return false;
  }
  QImageWriter writer(png, "png");
  if (!writer.write(figure_)) {
    message_->setText(QString("export failed: %1: %2").arg(png, writer.errorString()));
    return false;
  }
  const QFileInfo csv(csv_file);
  export_folder_ = csv.absolutePath();
  message_->setText(QString("exported %1 and %2 in %3")
                        .arg(csv.fileName(), QFileInfo(png).fileName(),
                             QDir::toNativeSeparators(csv.absolutePath())));
  return true;
}

bool ComparisonPanel::exportCsv(const QString& file) const {
  QString why;
  return writeTableCsv(*measured_, file, why);
}

}  // namespace nacelle::ui
