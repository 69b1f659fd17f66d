// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/program_step_table.hpp"

#include <QHeaderView>
#include <cmath>

namespace nacelle::ui {
namespace {

QString stepNumber(double v, int decimals) {
  return QString::number(v, 'f', decimals);
}

}  // namespace

using program::Step;
using program::StepKind;

ProgramStepTable::ProgramStepTable(const ProgramTerms& terms, QWidget* parent)
    : QTableWidget(0, kColumns, parent), terms_(terms) {
  setObjectName("programTable");
  setHorizontalHeaderLabels({"step", "x (m)", "y (m)", "θ (rad)", "time (s)", "profile / strategy",
                             "predicted peak (N)", "measured"});
  // The measured peak in a column of its own: appended to the prediction it fell off a
  // 1366-pixel screen.
  horizontalHeaderItem(kPeaks)->setToolTip(
      "Predicted peak drive force of two-arm / min-2 / min-inf along the move");
  horizontalHeaderItem(kMeasured)->setToolTip(
      "Peak drive force measured in the last run, with the strategy that ran it");
  verticalHeader()->setVisible(false);  // the step column numbers them
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  horizontalHeader()->setStretchLastSection(true);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setToolTip(
      "Double-click a cell to edit it: poses in m and rad, times in s, a profile (sine-ramp, "
      "cycloidal, quintic) or a strategy (two-arm, min-2, min-inf)");
  setColumnHidden(kTheta, !terms_.rotates);
  if (!terms_.strategies) {  // one prediction per step, and a profile alone
    setHorizontalHeaderItem(
        kPeaks, new QTableWidgetItem(
                    QString("predicted peak %1 (%2)").arg(terms_.peak_of).arg(terms_.peak_unit)));
    horizontalHeaderItem(kMeasured)->setToolTip(
        QString("Peak %1 measured in the last run").arg(terms_.peak_of));
    setHorizontalHeaderItem(kDetail, new QTableWidgetItem("profile"));
  }
  connect(this, &QTableWidget::cellChanged, this, [this](int row, int column) {
    if (!filling_) emit stepEdited(row, column);
  });
}

void ProgramStepTable::fill(const program::Program& program) {
  measured_peak_.assign(program.steps.size(), 0.0);
  measured_paused_.assign(program.steps.size(), false);
  filling_ = true;
  setRowCount(static_cast<int>(program.steps.size()));
  for (int row = 0; row < rowCount(); ++row) {
    const Step& s = program.steps[static_cast<std::size_t>(row)];
    const auto cell = [&](int column, const QString& text, bool editable) {
      auto* item = new QTableWidgetItem(text);
      Qt::ItemFlags flags = Qt::ItemIsSelectable | Qt::ItemIsEnabled;
      if (editable) flags |= Qt::ItemIsEditable;
      item->setFlags(flags);
      setItem(row, column, item);
    };
    cell(kKind, QString("%1 %2").arg(row + 1).arg(program::stepName(s.kind)), false);
    const bool move = s.kind == StepKind::kMove;
    cell(kX, move ? stepNumber(s.pose.x(), 4) : QString(), move);
    cell(kY, move ? stepNumber(s.pose.y(), 4) : QString(), move);
    cell(kTheta, move ? stepNumber(s.pose.z(), 4) : QString(), move);
    const bool timed = move || s.kind == StepKind::kDwell;
    cell(kTime, timed ? stepNumber(s.duration, 3) : QString(), timed);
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
}

void ProgramStepTable::setPredicted(std::vector<QString> predicted) {
  predicted_text_ = std::move(predicted);
  for (int row = 0; row < rowCount(); ++row) showPeaks(row);
}

void ProgramStepTable::markRefused(int refused) {
  filling_ = true;
  for (int row = 0; row < rowCount(); ++row)
    for (int column = 0; column < kColumns; ++column)
      if (QTableWidgetItem* cell = item(row, column))
        cell->setBackground(row == refused ? QBrush(QColor(120, 40, 36)) : QBrush());
  filling_ = false;
}

void ProgramStepTable::highlight(int step, const program::Program& program) {
  for (int row = 0; row < rowCount(); ++row)
    if (QTableWidgetItem* cell = item(row, kKind)) {
      QFont f = cell->font();
      f.setBold(row == step);
      cell->setFont(f);
      cell->setText(QString("%1%2 %3")
                        .arg(row == step ? "▶ " : "")
                        .arg(row + 1)
                        .arg(program::stepName(program.steps[static_cast<std::size_t>(row)].kind)));
    }
  if (step >= 0) scrollToItem(item(step, kKind));
}

void ProgramStepTable::setEditable(bool editable) {
  setEditTriggers(editable ? QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed
                           : QAbstractItemView::NoEditTriggers);
}

void ProgramStepTable::clearMeasured() {
  measured_peak_.assign(static_cast<std::size_t>(rowCount()), 0.0);
  measured_paused_.assign(static_cast<std::size_t>(rowCount()), false);
  for (int row = 0; row < rowCount(); ++row) showPeaks(row);
}

void ProgramStepTable::markPaused(int row) {
  if (row < 0 || row >= static_cast<int>(measured_paused_.size())) return;
  const auto k = static_cast<std::size_t>(row);
  if (measured_paused_[k]) return;
  measured_paused_[k] = true;
  showPeaks(row);
}

void ProgramStepTable::measure(int row, double peak, bool pausing) {
  if (row < 0 || row >= static_cast<int>(measured_peak_.size())) return;
  const auto k = static_cast<std::size_t>(row);
  if (pausing) markPaused(row);
  double& kept = measured_peak_[k];
  if (peak <= kept) return;
  kept = peak;
  showPeaks(row);
}

double ProgramStepTable::measuredPeak(int row) const {
  const auto k = static_cast<std::size_t>(row);
  return k < measured_peak_.size() ? measured_peak_[k] : 0.0;
}

void ProgramStepTable::showPeaks(int row) {
  QTableWidgetItem* predicted = item(row, kPeaks);
  QTableWidgetItem* measured = item(row, kMeasured);
  if (predicted == nullptr || measured == nullptr) return;
  const auto k = static_cast<std::size_t>(row);
  const QString p = k < predicted_text_.size() ? predicted_text_[k] : QString();
  const bool paused = k < measured_paused_.size() && measured_paused_[k];
  QString m = k < measured_peak_.size() && measured_peak_[k] > 0.0
                  ? QString::number(measured_peak_[k], 'f', terms_.peak_decimals)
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

bool editStep(Step& s, int column, const QString& text, QString& problem) {
  bool ok = false;
  const double value = text.toDouble(&ok);
  switch (column) {
    case ProgramStepTable::kX:
    case ProgramStepTable::kY:
    case ProgramStepTable::kTheta:
      if (!ok || !std::isfinite(value))
        problem = QString("'%1' is not a number").arg(text);
      else
        s.pose[column - ProgramStepTable::kX] = value;
      break;
    case ProgramStepTable::kTime:
      if (!ok || !std::isfinite(value) || value > 600.0 ||
          (s.kind == StepKind::kMove ? !(value > 0.0) : value < 0.0))
        problem = QString("'%1': a time in %2, 600] s")
                      .arg(text, s.kind == StepKind::kMove ? "(0" : "[0");
      else
        s.duration = value;
      break;
    case ProgramStepTable::kDetail:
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
      return false;
  }
  return true;
}

}  // namespace nacelle::ui
