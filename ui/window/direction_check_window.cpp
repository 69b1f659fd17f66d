// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/direction_check_window.hpp"

#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include "connection/rt_connection.hpp"
#include "link/link_names.hpp"
#include "model/telemetry_model.hpp"
#include "units/angles.hpp"
#include "window/restyle.hpp"

namespace nacelle::ui {
namespace {

const QColor kGrowsColour("#66bb6a");
const QColor kShrinksColour("#ef5350");

}  // namespace

QString DirectionCheckWindow::markText(DirectionMark mark) {
  switch (mark) {
    case DirectionMark::kGrows:
      return "grows ✓";
    case DirectionMark::kShrinks:
      return "shrinks ✗ — check position-scale's sign";
    case DirectionMark::kNotYet:
      break;
  }
  return "not moved yet";
}

DirectionCheckWindow::DirectionCheckWindow(const RtConnection& rt, const TelemetryModel& telemetry,
                                           const RobotTerms& robot, QWidget* parent)
    : QDialog(parent),
      rt_(rt),
      telemetry_(telemetry),
      robot_(robot),
      check_(robot.actuators, robot.hand_scale, robot.hand_unit == "deg" ? "deg" : "mm",
             robot.hand_threshold) {
  setObjectName("directionCheck");
  setWindowTitle("Direction check");
  setWindowModality(Qt::NonModal);
  setModal(false);
  auto* how = new QLabel(QString("With the %1 off, %2 each %3 by hand %4 by more than %5: its %6 "
                                 "must grow.")
                             .arg(robot.drives, robot.hand_verb, robot.hand_part, robot.hand_way,
                                  robot.handThresholdText(), robot.hand_measure),
                         this);
  how->setWordWrap(true);
  state_ = new QLabel(this);
  state_->setObjectName("directionCheckState");
  state_->setWordWrap(true);
  table_ = new QTableWidget(static_cast<int>(check_.drives()), kColumns, this);
  table_->setObjectName("directionCheckTable");
  table_->setHorizontalHeaderLabels({robot.drives.chopped(1), "what to do",
                                     QString("position (%1)").arg(check_.unit()),
                                     QString("change (%1)").arg(check_.unit()), "direction"});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->setFocusPolicy(Qt::NoFocus);
  for (int row = 0; row < table_->rowCount(); ++row) {
    const int n = row + 1;
    const QString drive = QString("%1 %2").arg(robot.hand_part).arg(n);
    const QString instruction = QString("%1 %2 %3 %4: it must grow")
                                    .arg(robot.hand_verb, robot.hand_part)
                                    .arg(n)
                                    .arg(robot.hand_way);
    const QString texts[kColumns] = {drive, instruction, "—", "—", markText({})};
    for (int column = 0; column < kColumns; ++column) {
      auto* item = new QTableWidgetItem(texts[column]);
      if (column == kPosition || column == kChange)
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, column, item);
    }
  }
  // Each column as wide as the widest text it will hold, so that a mark arriving later
  // ("shrinks ✗ — …") shows whole on its line: sized once with those texts, then emptied.
  table_->setWordWrap(false);
  const QString widest[kColumns] = {
      {}, {}, "-9999.99", "+9999.99", markText(DirectionMark::kShrinks)};
  for (int column = kPosition; column < kColumns; ++column)
    table_->item(0, column)->setText(widest[column]);
  table_->resizeColumnsToContents();
  for (int column = kPosition; column < kColumns; ++column)
    table_->item(0, column)->setText(column == kMark ? markText({}) : "—");
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  table_->setMinimumWidth(table_->horizontalHeader()->length() + 2 * table_->frameWidth());
  // Every row in view, no scroll bar: the table is as tall as its rows.
  int height = table_->horizontalHeader()->sizeHint().height() + 2 * table_->frameWidth();
  for (int row = 0; row < table_->rowCount(); ++row) height += table_->rowHeight(row);
  table_->setFixedHeight(height);
  pose_ = new QLabel(this);
  pose_->setObjectName("directionCheckPose");
  pose_->setWordWrap(true);
  start_again_ = new QPushButton("Start again", this);
  start_again_->setToolTip(
      "Every change back to 0 from the positions now: for the next drive, "
      "or after the robot was moved otherwise");
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  buttons->addButton(start_again_, QDialogButtonBox::ResetRole);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(how);
  layout->addWidget(state_);
  layout->addWidget(table_);
  layout->addWidget(pose_);
  layout->addWidget(buttons);
  connect(start_again_, &QPushButton::clicked, this, [this] { startAgain(0); });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
  // Another nacelle-rt, or a clock that went back: its positions are no start for these.
  connect(&telemetry_, &TelemetryModel::cleared, this, [this] { startAgain(0); });
  timer_ = new QTimer(this);
  timer_->setInterval(33);  // 30 Hz, the console's frame rate
  connect(timer_, &QTimer::timeout, this, &DirectionCheckWindow::pull);
  resize(sizeHint());
}

QString DirectionCheckWindow::stateText() const {
  return state_->text();
}

QString DirectionCheckWindow::poseText() const {
  return pose_->text();
}

void DirectionCheckWindow::showEvent(QShowEvent* event) {
  QDialog::showEvent(event);
  startAgain(0);  // "since the window opened"
  timer_->start();
  pull();
}

void DirectionCheckWindow::hideEvent(QHideEvent* event) {
  timer_->stop();  // a closed window draws nothing
  QDialog::hideEvent(event);
}

void DirectionCheckWindow::startAgain(std::uint64_t after_cycle) {
  check_.restart();
  last_cycle_ = 0;
  start_after_cycle_ = after_cycle;
}

void DirectionCheckWindow::pull() {
  const link::Status& s = rt_.status();
  const link::MachineState state = s.state;
  const bool up = rt_.connected();
  const bool drives_off = state == link::MachineState::kDisabled ||
                          state == link::MachineState::kFault ||
                          state == link::MachineState::kEstop;
  state_->setText(!up ? QString("no nacelle-rt: no positions to show")
                  : drives_off
                      ? QString("%1 off (%2): %3 %4 by hand")
                            .arg(robot_.drives, link::stateName(state).data(), robot_.hand_verb,
                                 robot_.actuators > 1 ? "them" : "it")
                      : QString("%1 ON (%2): switch them off (Disable) before you %3 the robot "
                                "by hand")
                            .arg(robot_.drives, link::stateName(state).data(), robot_.hand_verb));
  restyle(state_, up && !drives_off ? "color: #ffa726; font-weight: bold;" : "");
  if (!up || telemetry_.shown() == 0) return;
  // A homing moves every offset at once: a jump no hand made. The status that says so may come
  // before the telemetry does: the start is a sample of a later cycle.
  if (s.homed != homed_) {
    homed_ = s.homed;
    startAgain(s.cycle);
  }
  const link::TelemetrySample& sample = telemetry_.last();
  // Nothing new since the last tick, or from before the homing.
  if (sample.cycle == last_cycle_ || sample.cycle <= start_after_cycle_) return;
  last_cycle_ = sample.cycle;
  std::array<double, 4> q{};
  for (std::size_t i = 0; i < check_.drives(); ++i)
    q[i] = telemetry_.value(sample, "q" + std::to_string(i + 1));
  check_.update(q);
  constexpr int decimals = 2;  // 0.01 mm, 0.01°: well under what a hand feels
  for (std::size_t i = 0; i < check_.drives(); ++i) {
    const int row = static_cast<int>(i);
    table_->item(row, kPosition)->setText(QString::number(check_.position(i), 'f', decimals));
    table_->item(row, kChange)
        ->setText(QString("%1%2")
                      .arg(check_.change(i) > 0.0 ? "+" : "")
                      .arg(check_.change(i), 0, 'f', decimals));
    QTableWidgetItem* mark = table_->item(row, kMark);
    const DirectionMark m = check_.mark(i);
    mark->setText(markText(m));
    mark->setForeground(m == DirectionMark::kGrows     ? QBrush(kGrowsColour)
                        : m == DirectionMark::kShrinks ? QBrush(kShrinksColour)
                                                       : table_->palette().text());
  }
  // The pose the controller makes of these positions, which the mechanism view draws: the
  // robot the operator sees must be there.
  const QString assumed =
      s.homed == 0 ? QString(" (not homed: from the reference %1)").arg(robot_.pose) : QString();
  const QString theta = robot_.rotates
                            ? QString(", θ %1°").arg(
                                  units::degrees(telemetry_.value(sample, "pose_theta")), 0, 'f', 1)
                            : QString();
  pose_->setText(QString("estimated %1: x %2 m, y %3 m%4%5 — must be where you see the %6")
                     .arg(robot_.pose)
                     .arg(telemetry_.value(sample, "pose_x"), 0, 'f', 4)
                     .arg(telemetry_.value(sample, "pose_y"), 0, 'f', 4)
                     .arg(theta, assumed, robot_.end));
}

}  // namespace nacelle::ui
