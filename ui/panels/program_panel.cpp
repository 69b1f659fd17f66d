// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/program_panel.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSaveFile>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include <qcustomplot.h>

#include "config/program_file.hpp"
#include "connection/rt_connection.hpp"
#include "model/program_runner.hpp"
#include "plots/plot_style.hpp"
#include "plots/strategy_style.hpp"
#include "program/dextar_program_preview.hpp"
#include "widgets/message_line.hpp"
#include "window/save_dialog.hpp"

namespace nacelle::ui {
namespace {

using program::Step;
using program::StepKind;

enum Column { kKind, kX, kY, kTheta, kTime, kDetail, kPeaks, kMeasured, kColumns };

QString number(double v, int decimals) {
  return QString::number(v, 'f', decimals);
}

}  // namespace

ProgramPanel::ProgramPanel(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent)
    : QWidget(parent),
      rt_(rt),
      dynamics_(std::in_place, model),
      runner_(new ProgramRunner(rt, this)) {
  program_.robot = "archi";
  build();
}

ProgramPanel::ProgramPanel(RtConnection& rt, const five_bar::FiveBarModel& model,
                           const control::FiveBarControlSettings& control, QWidget* parent)
    : QWidget(parent),
      rt_(rt),
      five_bar_(std::in_place, model, control),
      dextar_(true),
      runner_(new ProgramRunner(rt, this)) {
  program_.robot = "dextar";
  build();
}

void ProgramPanel::build() {
  auto* layout = new QVBoxLayout(this);
  auto* file_row = new QHBoxLayout;
  open_ = new QPushButton("Open…", this);
  save_ = new QPushButton("Save…", this);
  teach_ = new QPushButton("Teach move", this);
  teach_->setToolTip("Add a move to where the robot is now (1 s, sine-ramp); edit it in the table");
  dwell_ = new QPushButton("+ dwell", this);
  strategy_ = new QPushButton("+ strategy", this);
  crossing_ = new QPushButton("+ crossing", this);
  crossing_->setToolTip("Add the singularity crossing (from P0 and back, 0.8 s)");
  remove_ = new QPushButton("Remove", this);
  up_ = new QPushButton("↑", this);
  down_ = new QPushButton("↓", this);
  up_->setToolTip("Move the selected step up");
  down_->setToolTip("Move the selected step down");
  // Two short rows: the panel shares a 560-pixel column on a 1366-pixel screen.
  for (QPushButton* b : {open_, save_, teach_, dwell_, dextar_ ? crossing_ : strategy_})
    file_row->addWidget(b);
  (dextar_ ? strategy_ : crossing_)->hide();
  file_row->addStretch(1);
  layout->addLayout(file_row);

  table_ = new QTableWidget(0, kColumns, this);
  table_->setObjectName("programTable");
  table_->setHorizontalHeaderLabels({"step", "x (m)", "y (m)", "θ (rad)", "time (s)",
                                     "profile / strategy", "predicted peak (N)", "measured"});
  // The measured peak in a column of its own: appended to the prediction it fell off a
  // 1366-pixel screen.
  table_->horizontalHeaderItem(kPeaks)->setToolTip(
      "Predicted peak drive force of two-arm / min-2 / min-inf along the move");
  table_->horizontalHeaderItem(kMeasured)->setToolTip(
      "Peak drive force measured in the last run, with the strategy that ran it");
  table_->verticalHeader()->setVisible(false);  // the step column numbers them
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setToolTip(
      "Double-click a cell to edit it: poses in m and rad, times in s, a profile (sine-ramp, "
      "cycloidal, quintic) or a strategy (two-arm, min-2, min-inf)");
  layout->addWidget(table_, 3);

  auto* repeat_row = new QHBoxLayout;
  for (QPushButton* b : {remove_, up_, down_}) repeat_row->addWidget(b);
  repeat_row->addSpacing(12);
  repeat_row->addWidget(new QLabel("repeat", this));
  repeat_ = new QSpinBox(this);
  repeat_->setRange(1, config::kMaxProgramRepeat);
  repeat_row->addWidget(repeat_);
  repeat_row->addStretch(1);
  layout->addLayout(repeat_row);
  verdict_ = new MessageLine(2, this);
  verdict_->setObjectName("programVerdict");
  layout->addWidget(verdict_);

  plot_ = new QCustomPlot(this);
  plot_->setMinimumHeight(130);
  plot_->setBackground(kPlotBackground);
  const QColor foreground = kPlotForeground;
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis}) styleAxis(axis);
  plot_->xAxis->setLabel("program time (s)");
  plot_->yAxis->setLabel("N");
  plot_->legend->setVisible(true);
  plot_->legend->setBrush(QColor(30, 32, 36, 200));
  plot_->legend->setTextColor(foreground);
  plot_->legend->setFont(QFont(font().family(), 8));
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->legend->setWrap(0);
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignLeft | Qt::AlignTop);
  for (int k = 0; k < 3; ++k) {
    QCPGraph* g = plot_->addGraph();
    g->setName(QString("%1 max |F|").arg(strategyText(k)));
    g->setPen(QPen(kStrategyColour[k], 1.5));
  }
  QCPGraph* limit = plot_->addGraph();
  limit->setName("limit");
  limit->setPen(QPen(QColor(239, 83, 80), 1.5, Qt::DashLine));
  plot_->setToolTip("Predicted largest drive force of each strategy along the program");
  layout->addWidget(plot_, 2);
  if (dextar_) {
    // No force distribution to compare: each move's predicted torque is in the table.
    plot_->hide();
    table_->setColumnHidden(kTheta, true);
    table_->setHorizontalHeaderItem(kPeaks, new QTableWidgetItem("predicted peak torque (N·m)"));
    table_->horizontalHeaderItem(kMeasured)->setToolTip(
        "Peak motor torque measured in the last run");
    table_->setHorizontalHeaderItem(kDetail, new QTableWidgetItem("profile"));
  }

  auto* run_row = new QHBoxLayout;
  run_ = new QPushButton("Run", this);
  pause_ = new QPushButton("Pause", this);
  pause_->setToolTip("A controlled stop on the path; Resume goes on to the same goal");
  resume_ = new QPushButton("Resume", this);
  step_ = new QPushButton("Step", this);
  step_->setToolTip("Run the next step alone, then pause");
  abort_ = new QPushButton("Abort", this);
  for (QPushButton* b : {run_, pause_, resume_, step_, abort_}) run_row->addWidget(b);
  progress_ = new MessageLine(1, this, false);
  progress_->setObjectName("programProgress");
  run_row->addWidget(progress_, 1);
  layout->addLayout(run_row);
  message_ = new MessageLine(2, this);
  message_->setObjectName("programMessage");
  layout->addWidget(message_);

  connect(open_, &QPushButton::clicked, this, [this] { askOpen(); });
  connect(save_, &QPushButton::clicked, this, [this] {
    askSaveFile(this, "Save program", "program.yaml", "Nacelle programs (*.yaml *.yml)",
                [this](const QString& file) { save(file); });
  });
  connect(teach_, &QPushButton::clicked, this, &ProgramPanel::teach);
  connect(dwell_, &QPushButton::clicked, this, [this] {
    Step s;
    s.kind = StepKind::kDwell;
    s.duration = 0.5;
    program_.steps.push_back(s);
    refill();
  });
  connect(strategy_, &QPushButton::clicked, this, [this] {
    Step s;
    s.kind = StepKind::kStrategy;
    s.strategy = distribution::Strategy::kMinInfinityNorm;
    program_.steps.push_back(s);
    refill();
  });
  connect(crossing_, &QPushButton::clicked, this, [this] {
    Step s;
    s.kind = StepKind::kCrossing;
    program_.steps.push_back(s);
    refill();
  });
  connect(remove_, &QPushButton::clicked, this, [this] {
    const int row = table_->currentRow();
    if (row < 0 || row >= static_cast<int>(program_.steps.size())) return;
    program_.steps.erase(program_.steps.begin() + row);
    refill();
  });
  const auto move_row = [this](int by) {
    const int row = table_->currentRow(), to = row + by;
    const int n = static_cast<int>(program_.steps.size());
    if (row < 0 || to < 0 || to >= n) return;
    std::swap(program_.steps[static_cast<std::size_t>(row)],
              program_.steps[static_cast<std::size_t>(to)]);
    refill();
    table_->selectRow(to);
  };
  connect(up_, &QPushButton::clicked, this, [move_row] { move_row(-1); });
  connect(down_, &QPushButton::clicked, this, [move_row] { move_row(1); });
  connect(repeat_, &QSpinBox::valueChanged, this, [this](int n) {
    program_.repeat = n;
    recheck();
  });
  connect(table_, &QTableWidget::cellChanged, this, &ProgramPanel::onCellChanged);
  connect(run_, &QPushButton::clicked, this, &ProgramPanel::run);
  connect(pause_, &QPushButton::clicked, this, &ProgramPanel::pause);
  connect(resume_, &QPushButton::clicked, this, &ProgramPanel::resume);
  connect(step_, &QPushButton::clicked, this, &ProgramPanel::step);
  connect(abort_, &QPushButton::clicked, this, &ProgramPanel::abort);
  connect(runner_, &ProgramRunner::stateChanged, this, [this] {
    progress_->setText(runner_->message());
    updateButtons();
  });
  connect(runner_, &ProgramRunner::stepChanged, this, &ProgramPanel::highlight);
  connect(&rt_, &RtConnection::statusUpdated, this, [this] {
    // The preview runs from where the robot is: again once it rests somewhere else (not at
    // 50 Hz while it moves, and not while the program itself runs).
    const link::Status& s = rt_.status();
    const archi::Pose at(s.pose[0], s.pose[1], s.pose[2]);
    const bool active = runner_->state() == ProgramRunner::State::kRunning ||
                        runner_->state() == ProgramRunner::State::kPausing;
    if (!active && !showing_run_ && s.state != link::MachineState::kMoving &&
        !program_.steps.empty() && (at - previewed_from_).norm() > 1e-3)
      recheck();
    updateButtons();
  });
  refill();
}

void ProgramPanel::askOpen() {
  // Modeless, like every dialog of the console: the E-STOP stays in reach.
  auto* dialog =
      new QFileDialog(this, "Open program", QString(), "Nacelle programs (*.yaml *.yml)");
  dialog->setObjectName("openProgramDialog");
  dialog->setFileMode(QFileDialog::ExistingFile);
  dialog->setOption(QFileDialog::DontUseNativeDialog);
  dialog->setWindowModality(Qt::NonModal);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &QFileDialog::fileSelected, this, [this](const QString& file) {
    if (!file.isEmpty()) open(file);
  });
  dialog->show();
}

QString ProgramPanel::message() const {
  return message_->text();
}

QString ProgramPanel::verdict() const {
  return verdict_->text();
}

void ProgramPanel::showMessage(const QString& text, bool problem) {
  message_->setText(text);
  message_->setTone(problem ? MessageLine::Tone::kWarning : MessageLine::Tone::kPlain);
}

bool ProgramPanel::open(const QString& file) {
  try {
    setProgram(config::loadProgram(file.toStdString(), program_.robot));
  } catch (const config::ConfigError& e) {
    showMessage(QString("cannot open: %1").arg(e.what()), true);
    return false;
  }
  showMessage(QString("opened %1").arg(QFileInfo(file).fileName()), false);
  return true;
}

bool ProgramPanel::save(const QString& file) {
  // Written whole or not at all: a failed save never leaves half a program behind.
  QSaveFile out(file);
  const std::string yaml = config::programYaml(program_);
  if (!out.open(QIODevice::WriteOnly) ||
      out.write(yaml.data(), static_cast<qint64>(yaml.size())) !=
          static_cast<qint64>(yaml.size()) ||
      !out.commit()) {
    showMessage(QString("cannot save %1: %2").arg(file, out.errorString()), true);
    return false;
  }
  showMessage(QString("saved %1").arg(QFileInfo(file).fileName()), false);
  return true;
}

void ProgramPanel::setProgram(const program::Program& program) {
  program_ = program;
  filling_ = true;
  repeat_->setValue(program_.repeat);
  filling_ = false;
  refill();
}

void ProgramPanel::teach() {
  const link::Status& s = rt_.status();
  Step step;
  step.kind = StepKind::kMove;
  step.pose = archi::Pose(s.pose[0], s.pose[1], dextar_ ? 0.0 : s.pose[2]);
  step.duration = 1.0;
  program_.steps.push_back(step);
  refill();
  table_->selectRow(static_cast<int>(program_.steps.size()) - 1);
  showMessage(QString("taught (%1, %2, %3)")
                  .arg(s.pose[0], 0, 'f', 4)
                  .arg(s.pose[1], 0, 'f', 4)
                  .arg(s.pose[2], 0, 'f', 4),
              false);
}

void ProgramPanel::refill() {
  // An edited program is another program: the last run's figures no longer apply.
  showing_run_ = false;
  measured_peak_.assign(program_.steps.size(), 0.0);
  measured_paused_.assign(program_.steps.size(), false);
  filling_ = true;
  table_->setRowCount(static_cast<int>(program_.steps.size()));
  for (int row = 0; row < table_->rowCount(); ++row) {
    const Step& s = program_.steps[static_cast<std::size_t>(row)];
    const auto cell = [&](int column, const QString& text, bool editable) {
      auto* item = new QTableWidgetItem(text);
      Qt::ItemFlags flags = Qt::ItemIsSelectable | Qt::ItemIsEnabled;
      if (editable) flags |= Qt::ItemIsEditable;
      item->setFlags(flags);
      table_->setItem(row, column, item);
    };
    cell(kKind, QString("%1 %2").arg(row + 1).arg(program::stepName(s.kind)), false);
    const bool move = s.kind == StepKind::kMove;
    cell(kX, move ? number(s.pose.x(), 4) : QString(), move);
    cell(kY, move ? number(s.pose.y(), 4) : QString(), move);
    cell(kTheta, move ? number(s.pose.z(), 4) : QString(), move);
    const bool timed = move || s.kind == StepKind::kDwell;
    cell(kTime, timed ? number(s.duration, 3) : QString(), timed);
    cell(kDetail,
         move ? QString::fromLatin1(trajectory::profileName(s.profile).data())
         : s.kind == StepKind::kStrategy
             ? QString::fromLatin1(distribution::strategyName(s.strategy).data())
             : QString(),
         move || s.kind == StepKind::kStrategy);
    cell(kPeaks, QString(), false);
    cell(kMeasured, QString(), false);
  }
  filling_ = false;
  recheck();
}

archi::Pose ProgramPanel::startPose() const {
  const link::Status& s = rt_.status();
  return archi::Pose(s.pose[0], s.pose[1], s.pose[2]);
}

void ProgramPanel::showPeaks(int row) {
  QTableWidgetItem* predicted = table_->item(row, kPeaks);
  QTableWidgetItem* measured = table_->item(row, kMeasured);
  if (predicted == nullptr || measured == nullptr) return;
  const auto k = static_cast<std::size_t>(row);
  const QString p = k < predicted_text_.size() ? predicted_text_[k] : QString();
  const bool paused = k < measured_paused_.size() && measured_paused_[k];
  QString m = k < measured_peak_.size() && measured_peak_[k] > 0.0
                  ? QString::number(measured_peak_[k], 'f', dextar_ ? 2 : 0)
                  : QString();
  if (!m.isEmpty() && paused) m += " (paused)";
  const QString tip =
      paused ? QString(
                   "Paused in this run: the measured peak includes the pause's controlled stop "
                   "and the move on from where it stopped; the prediction is for the step "
                   "run through.")
             : QString();
  const bool was = filling_;
  filling_ = true;
  if (predicted->text() != p) predicted->setText(p);
  if (measured->text() != m) measured->setText(m);
  if (measured->toolTip() != tip) measured->setToolTip(tip);
  filling_ = was;
}

double ProgramPanel::measuredPeak(int row) const {
  const auto k = static_cast<std::size_t>(row);
  return k < measured_peak_.size() ? measured_peak_[k] : 0.0;
}

void ProgramPanel::addSample(const link::TelemetrySample& s) {
  const ProgramRunner::State st = runner_->state();
  if (st != ProgramRunner::State::kRunning && st != ProgramRunner::State::kPausing) return;
  const int row = runner_->currentStep();
  if (row < 0 || row >= static_cast<int>(measured_peak_.size())) return;
  const StepKind kind = program_.steps[static_cast<std::size_t>(row)].kind;
  if (kind != StepKind::kMove && kind != StepKind::kCrossing) return;
  const auto k = static_cast<std::size_t>(row);
  if (st == ProgramRunner::State::kPausing && k < measured_paused_.size() && !measured_paused_[k]) {
    measured_paused_[k] = true;
    showPeaks(row);
  }
  // The applied commands: ARCHI's four drive forces, DexTAR's two motor torques.
  double peak = 0.0;
  for (int i = 0; i < (dextar_ ? 2 : 4); ++i) peak = std::max(peak, std::abs(s.applied[i]));
  double& kept = measured_peak_[static_cast<std::size_t>(row)];
  if (peak <= kept) return;
  kept = peak;
  showPeaks(row);
}

void ProgramPanel::recheckDextar() {
  const link::Status& s = rt_.status();
  const five_bar::Point start(s.pose[0], s.pose[1]);
  previewed_from_ = archi::Pose(s.pose[0], s.pose[1], 0.0);
  trajectory::FiveBarCheckLimits limits;
  limits.zone = s.alpha * s.epsilon > 0.0
                    ? s.alpha * s.epsilon
                    : five_bar_->settings().alpha * five_bar_->settings().epsilon;
  const program::DextarProgramPreview v =
      program_.steps.empty() ? program::DextarProgramPreview{}
                             : program::previewDextarProgram(program_, *five_bar_, start,
                                                             s.assembly_mode >= 0 ? 1 : -1, limits);
  // What Run and the highlight need, in the ARCHI preview's terms.
  preview_ = program::ProgramPreview{};
  static_cast<program::ProgramVerdict&>(preview_) = v;
  filling_ = true;
  predicted_text_.assign(program_.steps.size(), QString());
  for (const program::DextarStepPreview& sp : v.steps) {
    if (sp.pass != 1) continue;
    predicted_text_[static_cast<std::size_t>(sp.step - 1)] =
        sp.kind == StepKind::kMove || sp.kind == StepKind::kCrossing
            ? QString("%1 (motor %2)").arg(sp.peak_torque, 0, 'f', 2).arg(sp.peak_motor + 1)
            : QString();
  }
  for (int row = 0; row < table_->rowCount(); ++row) showPeaks(row);
  for (int row = 0; row < table_->rowCount(); ++row)
    for (int column = 0; column < kColumns; ++column)
      if (QTableWidgetItem* item = table_->item(row, column))
        item->setBackground(!v.ok && row == v.failed_step - 1 ? QBrush(QColor(120, 40, 36))
                                                              : QBrush());
  filling_ = false;
  if (program_.steps.empty()) {
    verdict_->setText("no steps: teach a move, or open a program");
    verdict_->setTone(MessageLine::Tone::kPlain);
  } else if (!v.ok) {
    verdict_->setText(QString("refused: %1").arg(QString::fromStdString(v.problem)));
    verdict_->setTone(MessageLine::Tone::kWarning);
  } else {
    verdict_->setText(QString("%1 s · peak %2 of %3 N·m (margin %4)")
                          .arg(v.duration, 0, 'f', 1)
                          .arg(v.peak_torque, 0, 'f', 2)
                          .arg(v.torque_limit, 0, 'f', 1)
                          .arg(v.margin, 0, 'f', 2));
    verdict_->setTone(MessageLine::Tone::kPlain);
  }
  updateButtons();
}

void ProgramPanel::recheck() {
  if (dextar_) return recheckDextar();
  const link::Status& s = rt_.status();
  program::PreviewOptions options;
  options.keep_samples = true;
  options.preload = s.preload;
  options.initial_strategy =
      static_cast<distribution::Strategy>(std::min<std::uint32_t>(s.strategy, 2));
  const archi::Pose start = startPose();
  previewed_from_ = start;
  preview_ = program_.steps.empty()
                 ? program::ProgramPreview{}
                 : program::previewArchiProgram(program_, *dynamics_, start, options);
  // Predicted peaks beside each step of the first pass.
  filling_ = true;
  predicted_text_.assign(program_.steps.size(), QString());
  for (const program::StepPreview& sp : preview_.steps) {
    if (sp.pass != 1 || sp.kind != StepKind::kMove) continue;
    predicted_text_[static_cast<std::size_t>(sp.step - 1)] =
        QString("%1 / %2 / %3")
            .arg(sp.load[0].peak_force, 0, 'f', 0)
            .arg(sp.load[1].peak_force, 0, 'f', 0)
            .arg(sp.load[2].peak_force, 0, 'f', 0);
  }
  for (int row = 0; row < table_->rowCount(); ++row) showPeaks(row);
  for (int row = 0; row < table_->rowCount(); ++row)
    for (int column = 0; column < kColumns; ++column)
      if (QTableWidgetItem* item = table_->item(row, column))
        item->setBackground(!preview_.ok && row == preview_.failed_step - 1
                                ? QBrush(QColor(120, 40, 36))
                                : QBrush());
  filling_ = false;
  // The preview plot: each strategy's largest drive force over program time.
  QVector<double> t, f[3];
  for (const program::PreviewSample& ps : preview_.samples) {
    t.append(ps.time);
    for (int k = 0; k < 3; ++k)
      f[k].append(ps.forces[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff());
  }
  for (int k = 0; k < 3; ++k) plot_->graph(k)->setData(t, f[k], true);
  const double end = std::max(preview_.duration, 0.1);
  plot_->graph(3)->setData({0.0, end}, {preview_.force_limit, preview_.force_limit});
  plot_->xAxis->setRange(0.0, end);
  double top = preview_.force_limit;
  for (int k = 0; k < 3; ++k)
    top = std::max(top, preview_.total[static_cast<std::size_t>(k)].peak_force);
  plot_->yAxis->setRange(0.0, 1.08 * std::max(top, 1.0));
  plot_->replot(QCustomPlot::rpQueuedReplot);
  // The answer the operator asks.
  if (program_.steps.empty()) {
    verdict_->setText("no steps: teach a move, or open a program");
  } else if (!preview_.ok) {
    verdict_->setText(QString("refused: %1").arg(QString::fromStdString(preview_.problem)));
    verdict_->setTone(MessageLine::Tone::kWarning);
  } else {
    QStringList within;
    for (const distribution::Strategy st : preview_.within_limit)
      within << QString::fromLatin1(distribution::strategyName(st).data());
    verdict_->setText(QString("%1 s · under %2 N throughout: %3 · peaks two-arm %4, min-2 %5, "
                              "min-inf %6 N")
                          .arg(preview_.duration, 0, 'f', 1)
                          .arg(preview_.force_limit, 0, 'f', 0)
                          .arg(within.isEmpty() ? QString("none") : within.join(", "))
                          .arg(preview_.total[0].peak_force, 0, 'f', 0)
                          .arg(preview_.total[1].peak_force, 0, 'f', 0)
                          .arg(preview_.total[2].peak_force, 0, 'f', 0));
    verdict_->setTone(MessageLine::Tone::kPlain);
  }
  // The path for the mechanism view: start, then every move's goal.
  std::vector<QPointF> path{QPointF(start.x(), start.y())};
  for (const Step& step : program_.steps)
    if (step.kind == StepKind::kMove) path.emplace_back(step.pose.x(), step.pose.y());
  emit pathChanged(path.size() > 1 ? path : std::vector<QPointF>{}, -1);
  updateButtons();
}

void ProgramPanel::onCellChanged(int row, int column) {
  if (filling_ || row < 0 || row >= static_cast<int>(program_.steps.size())) return;
  Step& s = program_.steps[static_cast<std::size_t>(row)];
  const QString text = table_->item(row, column)->text().trimmed();
  bool ok = false;
  const double value = text.toDouble(&ok);
  QString problem;
  switch (column) {
    case kX:
    case kY:
    case kTheta:
      if (!ok || !std::isfinite(value))
        problem = QString("'%1' is not a number").arg(text);
      else
        s.pose[column - kX] = value;
      break;
    case kTime:
      if (!ok || !std::isfinite(value) || value > 600.0 ||
          (s.kind == StepKind::kMove ? !(value > 0.0) : value < 0.0))
        problem = QString("'%1': a time in %2, 600] s")
                      .arg(text, s.kind == StepKind::kMove ? "(0" : "[0");
      else
        s.duration = value;
      break;
    case kDetail:
      if (s.kind == StepKind::kMove) {
        const auto profile = trajectory::parseProfile(text.toStdString());
        if (!profile)
          problem = QString("unknown profile '%1' (sine-ramp, cycloidal, quintic)").arg(text);
        else
          s.profile = *profile;
      } else {
        const auto strategy = distribution::parseStrategy(text.toStdString());
        if (!strategy)
          problem = QString("unknown strategy '%1' (two-arm, min-2, min-inf)").arg(text);
        else
          s.strategy = *strategy;
      }
      break;
    default:
      return;
  }
  if (!problem.isEmpty())
    showMessage(QString("step %1: %2: not changed").arg(row + 1).arg(problem), true);
  // Show what the program holds (the old value after a refusal), and what it now predicts.
  const int current = table_->currentRow();
  refill();
  table_->selectRow(current);
}

void ProgramPanel::updateButtons() {
  const link::Status& s = rt_.status();
  const ProgramRunner::State st = runner_->state();
  const bool active = st == ProgramRunner::State::kRunning ||
                      st == ProgramRunner::State::kPausing || st == ProgramRunner::State::kPaused;
  const bool editable = !active;
  for (QPushButton* b : {open_, teach_, dwell_, strategy_, crossing_, remove_, up_, down_})
    b->setEnabled(editable);
  table_->setEditTriggers(editable
                              ? QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed
                              : QAbstractItemView::NoEditTriggers);
  repeat_->setEnabled(editable);
  run_->setEnabled(!active && !program_.steps.empty() && preview_.ok &&
                   s.state == link::MachineState::kEnabled);
  run_->setToolTip(!preview_.ok
                       ? QString("refused: %1").arg(QString::fromStdString(preview_.problem))
                       : QString("Run the program from the robot's pose"));
  pause_->setEnabled(st == ProgramRunner::State::kRunning);
  resume_->setEnabled(st == ProgramRunner::State::kPaused &&
                      s.state == link::MachineState::kEnabled);
  step_->setEnabled(st == ProgramRunner::State::kPaused && s.state == link::MachineState::kEnabled);
  abort_->setEnabled(active);
}

void ProgramPanel::highlight(int step) {
  for (int row = 0; row < table_->rowCount(); ++row)
    if (QTableWidgetItem* item = table_->item(row, kKind)) {
      QFont f = item->font();
      f.setBold(row == step);
      item->setFont(f);
      item->setText(
          QString("%1%2 %3")
              .arg(row == step ? "▶ " : "")
              .arg(row + 1)
              .arg(program::stepName(program_.steps[static_cast<std::size_t>(row)].kind)));
    }
  if (step >= 0) table_->scrollToItem(table_->item(step, kKind));
  // The goal under way in the mechanism view: its index among the moves, counted from 1.
  int goal = -1;
  if (step >= 0) {
    goal = 0;
    for (int k = 0; k <= step; ++k)
      if (program_.steps[static_cast<std::size_t>(k)].kind == StepKind::kMove) ++goal;
  }
  std::vector<QPointF> path{
      QPointF(preview_.steps.empty() ? 0.0 : preview_.steps.front().from.x(),
              preview_.steps.empty() ? 0.0 : preview_.steps.front().from.y())};
  for (const Step& s : program_.steps)
    if (s.kind == StepKind::kMove) path.emplace_back(s.pose.x(), s.pose.y());
  emit pathChanged(path.size() > 1 ? path : std::vector<QPointF>{}, goal);
  progress_->setText(runner_->message());
}

bool ProgramPanel::run() {
  recheck();  // from where the robot is now
  if (!preview_.ok) {
    showMessage(QString("refused before it ran: %1").arg(QString::fromStdString(preview_.problem)),
                true);
    return false;
  }
  measured_peak_.assign(program_.steps.size(), 0.0);  // this run's, step by step
  measured_paused_.assign(program_.steps.size(), false);
  for (int row = 0; row < table_->rowCount(); ++row) showPeaks(row);
  const bool ok = runner_->start(program_);
  showing_run_ = ok;
  showMessage(ok ? QString() : runner_->message(), !ok);
  updateButtons();
  return ok;
}

void ProgramPanel::pause() {
  runner_->pause();
}

bool ProgramPanel::resume() {
  return runner_->resume();
}

bool ProgramPanel::step() {
  return runner_->step();
}

void ProgramPanel::abort() {
  runner_->abort();
}

}  // namespace nacelle::ui
