// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/identify_panel.hpp"

#include <qcustomplot.h>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "connection/rt_connection.hpp"
#include "model/identification_runner.hpp"
#include "plots/plot_style.hpp"
#include "widgets/message_line.hpp"
#include "window/question.hpp"
#include "window/save_dialog.hpp"

namespace nacelle::ui {
namespace {

QString number(double v) {
  return QString::number(v, 'g', 5);
}

}  // namespace

IdentifyPanel::IdentifyPanel(RtConnection& rt, TelemetryModel& telemetry, const RobotTerms& robot,
                             QWidget* parent)
    : QWidget(parent),
      rt_(rt),
      runner_(new IdentificationRunner(rt, telemetry, robot.robot, this)),
      robot_(robot) {
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(
      "Masses and friction from the robot's own motion, checked on a run the fit never sees. "
      "The robot moves: Abort or E-STOP stop it.",
      this);
  intro->setWordWrap(true);
  layout->addWidget(intro);

  // One line of settings: the panel shares its column with the plots' tabs.
  auto* settings = new QHBoxLayout;
  seed_ = new QSpinBox(this);
  seed_->setRange(1, 9999);
  seed_->setValue(1);
  seed_->setToolTip("The same seed designs the same excitation");
  periods_ = new QSpinBox(this);
  periods_->setRange(1, 100);
  periods_->setValue(robot.excitation_periods);
  periods_->setSuffix(robot.excitation_period);
  periods_->setToolTip("Periods of the excitation: more average the noise");
  validation_periods_ = new QSpinBox(this);
  validation_periods_->setRange(1, 100);
  validation_periods_->setValue(robot.validation_periods);
  validation_periods_->setSuffix(robot.validation_period);
  validation_periods_->setToolTip("Periods of the validation run, which the fit never sees");
  settings->addWidget(new QLabel("Seed", this));
  settings->addWidget(seed_);
  settings->addWidget(new QLabel("Excitation", this));
  settings->addWidget(periods_);
  settings->addWidget(new QLabel("Validation", this));
  settings->addWidget(validation_periods_);
  settings->addStretch();
  layout->addLayout(settings);

  auto* buttons = new QHBoxLayout;
  design_ = new QPushButton("Design", this);
  design_->setToolTip("Design the excitation and the validation run within the robot's limits");
  run_ = new QPushButton("Run", this);
  run_->setToolTip("Move to the excitation's start, run it, then the validation run (enabled)");
  abort_ = new QPushButton("Abort", this);
  abort_->setToolTip("Stop the run on its path: nothing is identified from it");
  save_ = new QPushButton("Save as robot config…", this);
  save_->setToolTip(
      "Write a robot config with the identified values (source: identified, the nominal kept "
      "beside), and its report");
  for (QPushButton* b : {design_, run_, abort_, save_}) buttons->addWidget(b);
  buttons->addStretch();
  layout->addLayout(buttons);
  message_ = new MessageLine(2, this);
  layout->addWidget(message_);

  table_ = new QTableWidget(0, 5, this);
  table_->setObjectName("identify-table");
  table_->setHorizontalHeaderLabels({"parameter", "nominal", "identified", "%σ", "base"});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setVisible(false);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(90);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->hide();  // until there is something to show: the preview has the room

  channel_ = new QComboBox(this);
  channel_->setToolTip("Which of the validation run's model-side forces to show");
  channel_->hide();
  figure_ = new QCustomPlot(this);
  figure_->setMinimumHeight(120);
  figure_->setBackground(kPlotBackground);
  for (QCPAxis* axis : {figure_->xAxis, figure_->yAxis}) styleAxis(axis);
  figure_->legend->setVisible(true);
  figure_->legend->setBrush(QColor(30, 32, 36, 150));
  figure_->legend->setTextColor(kPlotForeground);
  figure_->legend->setFont(QFont(font().family(), 8));
  figure_->legend->setVisible(false);  // until Design gives it something to name
  figure_->xAxis->setLabel("Design shows the excitation's path here");
  figure_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignRight | Qt::AlignTop);
  auto* lower = new QWidget(this);
  auto* lower_layout = new QVBoxLayout(lower);
  lower_layout->setContentsMargins(0, 0, 0, 0);
  lower_layout->addWidget(channel_);
  lower_layout->addWidget(figure_, 1);
  auto* split = new QSplitter(Qt::Vertical, this);
  split->addWidget(table_);
  split->addWidget(lower);
  split->setChildrenCollapsible(false);
  layout->addWidget(split, 1);

  connect(design_, &QPushButton::clicked, this, [this] {
    runner_->design(static_cast<unsigned>(seed_->value()), periods_->value(),
                    validation_periods_->value());
  });
  connect(run_, &QPushButton::clicked, this, [this] { runner_->run(); });
  connect(abort_, &QPushButton::clicked, runner_, &IdentificationRunner::abort);
  connect(save_, &QPushButton::clicked, this, &IdentifyPanel::askSave);
  connect(channel_, &QComboBox::currentIndexChanged, this, &IdentifyPanel::showChannel);
  connect(runner_, &IdentificationRunner::stateChanged, this, [this] {
    const IdentificationRunner::State s = runner_->state();
    if (s == IdentificationRunner::State::kDesigned) showDesign();
    if (s == IdentificationRunner::State::kDone) showResult();
    if (s == IdentificationRunner::State::kRunning) clearResult();
    refresh();
  });
  connect(runner_, &IdentificationRunner::progress, this, &IdentifyPanel::refresh);
  connect(&rt_, &RtConnection::statusUpdated, this, &IdentifyPanel::refresh);
  refresh();
}

QString IdentifyPanel::message() const {
  return runner_->message();
}

void IdentifyPanel::refresh() {
  using State = IdentificationRunner::State;
  const State s = runner_->state();
  const bool busy = s == State::kDesigning || s == State::kRunning || s == State::kSolving;
  const bool enabled = rt_.connected() && rt_.status().state == link::MachineState::kEnabled;
  design_->setEnabled(!busy);
  run_->setEnabled(!busy && runner_->runSeconds() > 0.0 && enabled);
  run_->setToolTip(enabled ? "Move to the excitation's start, run it, then the validation run"
                           : "Enable the robot first");
  abort_->setEnabled(s == State::kRunning);
  save_->setEnabled(s == State::kDone);
  seed_->setEnabled(!busy);
  periods_->setEnabled(!busy);
  validation_periods_->setEnabled(!busy);
  if (message_->property("shown").toString() != runner_->message()) {
    message_->setProperty("shown", runner_->message());
    message_->setText(runner_->message());
    message_->setTone(s == State::kFailed ? MessageLine::Tone::kError
                      : s == State::kDone ? MessageLine::Tone::kGood
                                          : MessageLine::Tone::kPlain);
  }
}

void IdentifyPanel::showDesign() {
  // The preview: where the excitation takes the robot over one period, from its start.
  channel_->clear();
  channel_->setEnabled(false);
  figure_->clearGraphs();
  const auto& path = runner_->previewPath();
  QVector<double> t, x, y;
  for (std::size_t i = 0; i < path.size(); ++i) {
    t.push_back(static_cast<double>(i) / static_cast<double>(path.size() - 1));
    x.push_back(1e3 * (path[i].first - path.front().first));
    y.push_back(1e3 * (path[i].second - path.front().second));
  }
  const QColor colours[2] = {QColor(79, 195, 247), QColor(239, 83, 80)};
  const QVector<double>* values[2] = {&x, &y};
  const char* names[2] = {"x from the start", "y from the start"};
  for (int k = 0; k < 2; ++k) {
    QCPGraph* g = figure_->addGraph();
    g->setName(names[k]);
    g->setPen(QPen(colours[k], 1.5));
    g->setData(t, *values[k]);
  }
  figure_->legend->setVisible(true);
  figure_->xAxis->setLabel("one period of the designed excitation (share of the period)");
  figure_->yAxis->setLabel("mm");
  figure_->rescaleAxes();
  figure_->replot();
  table_->setRowCount(0);
  table_->hide();
  channel_->hide();
  std::vector<QPointF> points;
  for (const auto& p : path) points.emplace_back(p.first, p.second);
  emit pathChanged(points, -1);
}

void IdentifyPanel::showResult() {
  const identify::Solved* solved = runner_->solved();
  if (!solved) return;
  table_->setRowCount(0);
  for (const identify::IdentifiedKey& k : solved->keys) {
    const std::size_t n = std::max<std::size_t>(1, k.nominal.size());
    for (std::size_t i = 0; i < n; ++i) {
      const int row = table_->rowCount();
      table_->insertRow(row);
      // The key without its section ("masses.", "friction.", "model."): the column fits the
      // panel; the tooltip has the config's whole key.
      const QString key = QString::fromStdString(k.key);
      const QString name = key.section('.', 1) +
                           (k.per_drive ? QString("[%1]").arg(i + 1) : QString()) + " (" +
                           QString::fromStdString(k.unit) + ")";
      const bool identified = i < k.identified.size();
      const bool base = i < k.base.size() && k.base[i];
      const QString cells[5] = {
          name, i < k.nominal.size() ? number(k.nominal[i]) : QString(),
          identified ? number(k.identified[i]) : QString("not identified: kept"),
          identified && i < k.sigma_percent.size() && std::isfinite(k.sigma_percent[i])
              ? QString::number(k.sigma_percent[i], 'f', 2)
              : QString("—"),
          base ? QString("base") : QString("not base")};
      for (int c = 0; c < 5; ++c) table_->setItem(row, c, new QTableWidgetItem(cells[c]));
      table_->item(row, 0)->setToolTip(key + " in the robot config");
    }
  }
  channel_->blockSignals(true);
  channel_->clear();
  for (const std::string& c : solved->channels) channel_->addItem(QString::fromStdString(c));
  channel_->blockSignals(false);
  channel_->setEnabled(true);
  table_->show();
  channel_->show();
  showChannel(0);
}

void IdentifyPanel::clearResult() {
  // A run under way is not the last one's result.
  if (table_->rowCount() == 0) return;
  table_->setRowCount(0);
  table_->hide();
  channel_->hide();
  showDesign();
}

void IdentifyPanel::showChannel(int channel) {
  const identify::Solved* solved = runner_->solved();
  if (!solved || channel < 0 || channel >= static_cast<int>(solved->measured.size())) return;
  figure_->clearGraphs();
  const auto& measured = solved->measured[static_cast<std::size_t>(channel)];
  const auto& predicted = solved->predicted[static_cast<std::size_t>(channel)];
  QVector<double> n, m, p;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    n.push_back(static_cast<double>(i));
    m.push_back(measured[i]);
    p.push_back(predicted[i]);
  }
  QCPGraph* g = figure_->addGraph();
  // Measured wide and under, predicted thin and dashed on top: where they agree both show.
  g->setName("measured");
  g->setPen(QPen(QColor(120, 144, 156), 4.0));
  g->setData(n, m);
  g = figure_->addGraph();
  g->setName("predicted (identified model)");
  g->setPen(QPen(QColor(255, 167, 38), 1.5, Qt::DashLine));
  g->setData(n, p);
  figure_->xAxis->setLabel("validation run, equation (filtered, decimated)");
  figure_->yAxis->setLabel(
      QString::fromStdString(solved->channels[static_cast<std::size_t>(channel)]));
  figure_->rescaleAxes();
  figure_->replot();
}

bool IdentifyPanel::saveTo(const QString& file) {
  QString why;
  if (!runner_->save(file, &why)) {
    message_->setText("not saved: " + why);
    message_->setTone(MessageLine::Tone::kError);
    return false;
  }
  message_->setText("saved " + file + " (and its .report.json)");
  message_->setTone(MessageLine::Tone::kGood);
  return true;
}

void IdentifyPanel::askSave() {
  askSaveFile(this, "Save the identified robot config", robot_.identified_file,
              "Robot config (*.yaml)", [this](const QString& file) {
                if (!saveTo(file) || !rt_.startedRt()) return;
                askQuestion(this, "identify-restart", "Restart nacelle-rt",
                            "Restart nacelle-rt on " + file +
                                "? The robot's drives go off while it restarts.",
                            [this, file](bool yes) {
                              if (!yes) return;
                              rt_.setConfig(file);
                              rt_.restart();
                            });
              });
}

}  // namespace nacelle::ui
