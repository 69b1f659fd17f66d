#include "panels/comparison_panel.hpp"

#include <QComboBox>
#include <QFile>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTextStream>
#include <QVBoxLayout>
#include <cmath>

#include "connection/rt_connection.hpp"
#include "plots/live_plot.hpp"

namespace nacelle::ui {
namespace {

const char* kNames[3] = {"two-arm", "min-2", "min-inf"};
const double kPaperPeak[3] = {152.0, 141.0, 120.0};
const QColor kStrategyColour[3] = {QColor(255, 167, 38), QColor(79, 195, 247),
                                   QColor(102, 187, 106)};
constexpr double kForceLimit = 750.0;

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

ComparisonPanel::ComparisonPanel(RtConnection& rt, QWidget* parent) : QWidget(parent), rt_(rt) {
  std::vector<LivePlot::Channel> channels;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i)
      channels.push_back(
          {QString("%1 F%2").arg(kNames[k]).arg(i + 1), kStrategyColour[k].darker(100 + 25 * i)});
  overlay_ = new LivePlot("forces of every strategy", "N", channels, this);
  std::vector<LivePlot::Channel> null_channels;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i)
      null_channels.push_back(
          {QString("%1 n%2").arg(kNames[k]).arg(i + 1), kStrategyColour[k].darker(100 + 25 * i)});
  null_overlay_ = new LivePlot("null-space projection of every strategy", "N", null_channels, this);
  null_overlay_->setToolTip("What each strategy's forces do that moves nothing (min-2 has none)");
  overlay_->setToolTip(
      "Drive forces of all three strategies computed on the same state every cycle; "
      "the applied strategy is drawn thicker");
  // The columns endBatch() fills, in its order (the measured table's, less the errors).
  live_ = makeTable(this,
                    {"strategy", "peak |F| (N)", "vs min-2", "paper (N)", "RMS (N)", "F1", "F2",
                     "F3", "F4", "margin to 750 N"},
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
    auto* b = new QPushButton(kNames[k], this);
    b->setToolTip(
        QString("Switch to %1 with a 50 ms blend; the overlay shows the switch").arg(kNames[k]));
    connect(b, &QPushButton::clicked, this, [this, k] { apply(k); });
    apply_row->addWidget(b);
  }
  measured_ = makeTable(this,
                        {"strategy", "peak |F| (N)", "vs min-2", "paper (N)", "RMS (N)", "F1", "F2",
                         "F3", "F4", "err xy (mm)", "err θ (°)", "margin (N)"},
                        3);
  measured_->setToolTip("Measured on nacelle-rt, each strategy driving the move in turn");
  preset_ = new QComboBox(this);
  preset_->addItems({"the paper's 400 ms move", "its return"});
  compare_ = new QPushButton("Compare on this move", this);
  compare_->setToolTip(
      "nacelle-rt runs the move once per strategy, back to the start between runs");
  export_ = new QPushButton("Export…", this);
  export_->setToolTip("The measured table as CSV, and the panel as PNG next to it");
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 3);
  progress_->setFormat("run %v of 3");
  message_ = new QLabel(this);
  message_->setWordWrap(true);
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
    set(live_, k, 0, kNames[k]);
    set(live_, k, 3, QString::number(kPaperPeak[k], 'f', 0));
    set(measured_, k, 0, kNames[k]);
    set(measured_, k, 3, QString::number(kPaperPeak[k], 'f', 0));
  }
  connect(compare_, &QPushButton::clicked, this, [this] { compare(preset_->currentIndex()); });
  connect(export_, &QPushButton::clicked, this, [this] {
    const QString base = QString("nacelle-comparison");
    const bool ok = exportCsv(base + ".csv") && grab().save(base + ".png");
    message_->setText(ok ? "exported nacelle-comparison.csv and .png in the working folder"
                         : "export failed");
  });
  connect(&rt_, &RtConnection::statusUpdated, this, &ComparisonPanel::onStatus);
}

void ComparisonPanel::addSample(const link::TelemetrySample& s) {
  overlay_->append(s.time, &s.strategy_forces[0][0]);
  null_overlay_->append(s.time, &s.strategy_null[0][0]);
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
    set(live_, k, 0, QString(kNames[k]) + (static_cast<int>(applied_) == k ? "  (applied)" : ""));
    set(live_, k, 1, QString::number(peak[k], 'f', 1));
    set(live_, k, 2,
        k == 1 || peak[1] <= 0 ? QString("ref")
                               : QString("%1 %").arg(100.0 * (peak[k] / peak[1] - 1.0), 0, 'f', 1));
    set(live_, k, 4, QString::number(rms[k], 'f', 1));
    for (int i = 0; i < 4; ++i) set(live_, k, 5 + i, QString::number(per_drive[k][i], 'f', 1));
    set(live_, k, 9, QString::number(kForceLimit - peak[k], 'f', 1));
  }
}

bool ComparisonPanel::apply(int strategy) {
  link::Command c{};
  c.type = link::CommandType::kSetStrategy;
  c.strategy = strategy;
  c.blend_time = 0.05;
  const link::Reply r = rt_.request(c);
  message_->setText(r.status == link::ReplyStatus::kAccepted
                        ? QString("applied %1 (50 ms blend)").arg(kNames[strategy])
                        : QString("refused: %1").arg(r.text));
  return r.status == link::ReplyStatus::kAccepted;
}

void ComparisonPanel::setOverCurrentMove(bool over_move) {
  over_move_ = over_move;
  window_.clear();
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
    message_->setText("done: measured on nacelle-rt; the robot is back at its start");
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
    set(measured_, k, 11, QString::number(kForceLimit - r.peak_force, 'f', 1));
  }
}

bool ComparisonPanel::exportCsv(const QString& file) const {
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream text(&out);
  for (int c = 0; c < measured_->columnCount(); ++c)
    text << (c ? "," : "") << measured_->horizontalHeaderItem(c)->text();
  text << "\n";
  for (int r = 0; r < measured_->rowCount(); ++r) {
    for (int c = 0; c < measured_->columnCount(); ++c)
      text << (c ? "," : "") << (measured_->item(r, c) ? measured_->item(r, c)->text() : QString());
    text << "\n";
  }
  return text.status() == QTextStream::Ok;
}

}  // namespace nacelle::ui
