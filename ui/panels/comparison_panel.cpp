// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/comparison_panel.hpp"

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImageWriter>
#include <QLabel>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTextStream>
#include <QVBoxLayout>
#include <cmath>
#include <vector>

#include <qcustomplot.h>
#include "connection/rt_connection.hpp"
#include "plots/live_plot.hpp"
#include "plots/plot_style.hpp"
#include "plots/strategy_style.hpp"
#include "widgets/message_line.hpp"
#include "window/save_dialog.hpp"

namespace nacelle::ui {
namespace {

const double kPaperPeak[3] = {152.0, 141.0, 120.0};
const char* kPresetNames[2] = {"the paper's 400 ms move", "its return"};
const char* kPresetFiles[2] = {"archi-paper", "archi-paper-return"};
const QString kNothingCompared = QStringLiteral("nothing compared yet: run Compare first");
// The exported figure: the same size whatever the panel's, so two exports compare.
constexpr int kFigureWidth = 1500, kFigureHeight = 800, kCaptionHeight = 34;
constexpr double kLeadIn = ComparisonRecording::kLeadIn, kTrail = ComparisonRecording::kTrail;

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
  t->setMinimumHeight(30 + 26 * rows);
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

ComparisonPanel::ComparisonPanel(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent)
    : QWidget(parent), rt_(rt), force_limit_(archi::maxDriveForce(model)) {
  std::vector<LivePlot::Channel> channels;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i)
      channels.push_back({QString("%1 F%2").arg(strategyText(k)).arg(i + 1),
                          kStrategyColour[k].darker(100 + 25 * i)});
  overlay_ = new LivePlot("forces of every strategy", "N", channels, this);
  std::vector<LivePlot::Channel> null_channels;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i)
      null_channels.push_back({QString("%1 n%2").arg(strategyText(k)).arg(i + 1),
                               kStrategyColour[k].darker(100 + 25 * i)});
  null_overlay_ = new LivePlot("null-space projection of every strategy", "N", null_channels, this);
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
  // The columns endBatch() fills, in its order (the measured table's, less the errors).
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
  connect(export_, &QPushButton::clicked, this, [this] {
    if (figure_.isNull()) {
      message_->setText(kNothingCompared);
      return;
    }
    const QString folder = export_folder_.isEmpty() ? QDir::currentPath() : export_folder_;
    const QString suggested = QDir(folder).filePath(
        QString("nacelle-comparison-%1.csv").arg(kPresetFiles[compared_preset_]));
    askSaveFile(this, "Export the comparison (table as CSV, figure as PNG beside it)", suggested,
                "CSV table (*.csv)", [this](const QString& file) { exportChosen(file); });
  });
  connect(&rt_, &RtConnection::statusUpdated, this, &ComparisonPanel::onStatus);
  connect(&rt_, &RtConnection::connectionChanged, this, [this](bool connected) {
    if (!connected) abandonComparison("comparison lost: nacelle-rt went away");
  });
  overlay_->setMinimumSpan(20.0);
  null_overlay_->setMinimumSpan(20.0);
}

void ComparisonPanel::addSample(const link::TelemetrySample& s) {
  overlay_->append(s.time, &s.strategy_forces[0][0]);
  null_overlay_->append(s.time, &s.strategy_null[0][0]);
  if (comparing_) recording_.add(s);
  // Over the current move: start afresh when a motion begins.
  const auto moving = static_cast<std::uint32_t>(link::MachineState::kMoving);
  if (over_move_ && s.state == moving && previous_state_ != moving) window_.clear();
  previous_state_ = s.state;
  if (over_move_ && s.state != moving && !window_.empty()) return;  // keep the last move's figures
  Peaks p{s.time, {}, {}};
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 4; ++i) p.abs[k][i] = std::abs(s.strategy_forces[k][i]);
    p.sum_squares[k] = s.strategy_norm2[k] * s.strategy_norm2[k];
  }
  window_.push_back(p);
  applied_ = s.strategy;
}

void ComparisonPanel::endBatch() {
  while (!over_move_ && !window_.empty() &&
         window_.front().time < window_.back().time - overlay_->window())
    window_.pop_front();
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i) {
      const double width = static_cast<int>(applied_) == k ? 2.5 : 1.0;
      overlay_->setChannelWidth(4 * k + i, width);
      null_overlay_->setChannelWidth(4 * k + i, width);
    }
  overlay_->endBatch();
  null_overlay_->endBatch();
  // The table is for eyes: none while its tab is hidden (the samples are kept for it).
  if (window_.empty() || !isVisible() || live_->viewport()->visibleRegion().isEmpty()) return;
  double peak[3] = {}, rms[3] = {}, per_drive[3][4] = {};
  for (const Peaks& p : window_)
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 4; ++i) {
        per_drive[k][i] = std::max(per_drive[k][i], p.abs[k][i]);
        peak[k] = std::max(peak[k], p.abs[k][i]);
      }
      rms[k] += p.sum_squares[k];
    }
  for (int k = 0; k < 3; ++k) {
    rms[k] = std::sqrt(rms[k] / (4.0 * static_cast<double>(window_.size())));
    set(live_, k, 0, strategyText(k) + (static_cast<int>(applied_) == k ? "  (applied)" : ""));
    set(live_, k, 1, QString::number(peak[k], 'f', 1));
    set(live_, k, 2,
        k == 1 || peak[1] <= 0 ? QString("ref")
                               : QString("%1 %").arg(100.0 * (peak[k] / peak[1] - 1.0), 0, 'f', 1));
    set(live_, k, 4, QString::number(rms[k], 'f', 1));
    for (int i = 0; i < 4; ++i) set(live_, k, 5 + i, QString::number(per_drive[k][i], 'f', 1));
    set(live_, k, 9, QString::number(force_limit_ - peak[k], 'f', 1));
  }
}

bool ComparisonPanel::apply(int strategy) {
  link::Command c{};
  c.type = link::CommandType::kSetStrategy;
  c.strategy = strategy;
  c.blend_time = 0.05;
  const link::Reply r = rt_.request(c);
  message_->setText(r.status == link::ReplyStatus::kAccepted
                        ? QString("applied %1 (50 ms blend)").arg(strategyText(strategy))
                        : QString("refused: %1").arg(r.text));
  return r.status == link::ReplyStatus::kAccepted;
}

void ComparisonPanel::setOverCurrentMove(bool over_move) {
  over_move_ = over_move;
  window_.clear();
}

void ComparisonPanel::clearLive() {
  overlay_->clear();
  null_overlay_->clear();
  window_.clear();
  abandonComparison("comparison lost: nacelle-rt restarted");
}

void ComparisonPanel::abandonComparison(const QString& why) {
  if (!comparing_) return;
  comparing_ = false;
  message_->setText(why);
}

bool ComparisonPanel::compare(int preset) {
  link::Command c{};
  c.type = link::CommandType::kCompare;
  c.preset = preset;
  const link::Reply r = rt_.request(c, 2000);
  if (r.status != link::ReplyStatus::kAccepted) {
    message_->setText(QString("refused: %1").arg(r.text));
    return false;
  }
  comparing_ = true;
  comparison_id_ = r.command_id;
  compared_preset_ = std::clamp(preset, 0, 1);
  recording_.clear();
  progress_->setValue(0);
  message_->setText("comparing: each strategy drives the move in turn");
  return true;
}

void ComparisonPanel::onStatus() {
  const link::Status& s = rt_.status();
  compare_->setEnabled(!comparing_ && s.state == link::MachineState::kEnabled);
  if (!comparing_ || s.comparison_id != comparison_id_) return;
  progress_->setValue(static_cast<int>(s.comparison_runs_done));
  if (s.comparison_state == link::ComparisonState::kDone) {
    comparing_ = false;
    fillMeasured(s);
    takeFigure(s);
    message_->setText(
        "done: measured on nacelle-rt; the robot is back at its start. Export saves the table "
        "and the figure of the three runs");
  } else if (s.comparison_state == link::ComparisonState::kFailed) {
    comparing_ = false;
    message_->setText(QString("comparison stopped: %1").arg(s.comparison_text));
  }
}

void ComparisonPanel::fillMeasured(const link::Status& s) {
  const double reference = s.comparison[1].peak_force;
  for (int k = 0; k < 3; ++k) {
    const link::ComparisonRun& r = s.comparison[k];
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

void ComparisonPanel::takeFigure(const link::Status& s) {
  // One column per run (its strategy applied, drawn thicker), forces above, null-space
  // projections below, every column on the same scales so the runs compare at a glance.
  const QColor background = kPlotBackground, foreground = kPlotForeground;
  double duration = 0.0;
  QCPRange range[2] = {QCPRange(-1.0, 1.0), QCPRange(-1.0, 1.0)};
  for (int k = 0; k < 3; ++k) {
    const ComparisonRecording::Run& r = recording_.run(k);
    if (r.begin >= 0.0) duration = std::max(duration, r.end - r.begin);
    for (const ComparisonRecording::Sample& f : r.samples)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          range[0].expand(f.force[j][i]);
          range[1].expand(f.null[j][i]);
        }
  }
  QCustomPlot plot;  // offscreen, once per comparison
  plot.setBackground(background);
  plot.plotLayout()->clear();
  for (int k = 0; k < 3; ++k) {
    const ComparisonRecording::Run& r = recording_.run(k);
    const QString detail =
        r.samples.empty() ? QString("no telemetry of this run")
                          : QString("peak |F| %1 N (paper %2 N)%3")
                                .arg(s.comparison[k].peak_force, 0, 'f', 1)
                                .arg(kPaperPeak[k], 0, 'f', 0)
                                .arg(r.truncated ? QString(", cut: too long to keep") : QString());
    auto* title = new QCPTextElement(
        &plot, QString("run %1: %2 applied · %3").arg(k + 1).arg(strategyText(k), detail),
        QFont(font().family(), 10, QFont::Bold));
    title->setTextColor(kStrategyColour[k]);
    plot.plotLayout()->addElement(0, k, title);
    for (int row = 0; row < 2; ++row) {
      auto* rect = new QCPAxisRect(&plot);
      plot.plotLayout()->addElement(1 + row, k, rect);
      QCPAxis* x = rect->axis(QCPAxis::atBottom);
      QCPAxis* y = rect->axis(QCPAxis::atLeft);
      for (QCPAxis* axis : {x, y}) styleAxis(axis);
      x->setRange(-kLeadIn, duration + kTrail);
      const double pad = 0.06 * range[row].size();
      y->setRange(range[row].lower - pad, range[row].upper + pad);
      if (k == 0) y->setLabel(row == 0 ? "drive forces (N)" : "null-space projection (N)");
      if (row == 1) x->setLabel("s from the start of the measured move");
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          QCPGraph* graph = plot.addGraph(x, y);
          QPen pen(kStrategyColour[j].darker(100 + 25 * i));
          pen.setWidthF(j == k ? 2.5 : 1.0);
          graph->setPen(pen);
          QVector<double> keys, values;
          keys.reserve(static_cast<qsizetype>(r.samples.size()));
          values.reserve(static_cast<qsizetype>(r.samples.size()));
          for (const ComparisonRecording::Sample& f : r.samples) {
            keys.append(f.time - r.begin);
            values.append(row == 0 ? f.force[j][i] : f.null[j][i]);
          }
          graph->setData(keys, values, true);
        }
    }
  }
  plot.plotLayout()->setRowStretchFactors({0.01, 3.0, 2.0});
  const QPixmap picture = plot.toPixmap(kFigureWidth, kFigureHeight - kCaptionHeight);

  QImage figure(kFigureWidth, kFigureHeight, QImage::Format_RGB32);
  figure.fill(background);
  QPainter painter(&figure);
  painter.setPen(foreground);
  painter.setFont(QFont(font().family(), 10));
  const QString caption =
      QString(
          "Compared on nacelle-rt, %1: all three strategies computed on the same state "
          "every cycle, the applied one thick; F1 to F4 from light to dark. Measured "
          "peaks: two-arm %2 N, min-2 %3 N, min-inf %4 N.")
          .arg(kPresetNames[compared_preset_])
          .arg(s.comparison[0].peak_force, 0, 'f', 1)
          .arg(s.comparison[1].peak_force, 0, 'f', 1)
          .arg(s.comparison[2].peak_force, 0, 'f', 1);
  painter.drawText(QRect(10, 0, kFigureWidth - 20, kCaptionHeight),
                   Qt::AlignLeft | Qt::AlignVCenter, caption);
  painter.drawPixmap(0, kCaptionHeight, picture);
  painter.end();
  figure_ = figure;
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
  if (!writeCsv(csv_file, why)) {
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
  return writeCsv(file, why);
}

bool ComparisonPanel::writeCsv(const QString& file, QString& why) const {
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Text)) {
    why = QString("%1: %2").arg(file, out.errorString());
    return false;
  }
  QTextStream text(&out);
  for (int c = 0; c < measured_->columnCount(); ++c)
    text << (c ? "," : "") << measured_->horizontalHeaderItem(c)->text();
  text << "\n";
  for (int r = 0; r < measured_->rowCount(); ++r) {
    for (int c = 0; c < measured_->columnCount(); ++c)
      text << (c ? "," : "") << (measured_->item(r, c) ? measured_->item(r, c)->text() : QString());
    text << "\n";
  }
  text.flush();
  if (text.status() != QTextStream::Ok || out.error() != QFileDevice::NoError) {
    why = QString("%1: %2").arg(file, out.errorString());
    return false;
  }
  return true;
}

}  // namespace nacelle::ui
