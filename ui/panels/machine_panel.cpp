// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/machine_panel.hpp"

#include <algorithm>
#include <array>

#include <QAction>
#include <QFontMetricsF>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>

#include "connection/rt_connection.hpp"
#include "link/link_names.hpp"
#include "panels/home_dialog.hpp"
#include "widgets/message_line.hpp"
#include "window/restyle.hpp"

namespace nacelle::ui {

namespace {

const QColor kProblemColour("#ff6b5e");
const QColor kHomedColour("#66bb6a");

}  // namespace

MachinePanel::MachinePanel(RtConnection& rt, const RobotTerms& robot, QWidget* parent)
    : QWidget(parent), rt_(rt), robot_(robot) {
  state_ = new QLabel("no nacelle-rt", this);
  state_->setObjectName("machineState");
  QFont big = state_->font();
  big.setPointSizeF(big.pointSizeF() * 1.6);
  big.setBold(true);
  state_->setFont(big);
  state_point_size_ = big.pointSizeF();
  state_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // never widens the column
  // Three lines reserved under the buttons, whatever the message: a refusal once widened the
  // dock and moved every button of this panel.
  fault_ = new MessageLine(3, this);
  fault_->setColour(kProblemColour);
  enable_ = new QPushButton("Enable", this);
  disable_ = new QPushButton("Disable", this);
  reset_ = new QPushButton("Reset", this);
  recovery_ = new QPushButton("Enable in limit recovery", this);
  recovery_->setObjectName("enableRecovery");
  recovery_->setStyleSheet("color: #ffa726;");
  recovery_->setToolTip(
      "The robot rests beyond a soft limit: enable it for slow jogs back inside only");
  // Its place is kept while it is hidden, and its text never widens the column.
  QSizePolicy keep = recovery_->sizePolicy();
  keep.setRetainSizeWhenHidden(true);
  keep.setHorizontalPolicy(QSizePolicy::Ignored);
  recovery_->setSizePolicy(keep);
  recovery_->hide();
  // Beside the recovery button, in the row kept for what comes and goes: it goes for good once
  // the robot is homed, and nothing above or beside it moves then.
  home_ = new QPushButton("Home…", this);
  home_->setObjectName("home");
  home_->setStyleSheet("color: #ffa726;");
  home_->setToolTip(
      "Not homed (incremental encoders): put the robot at its fixture with the drives off and "
      "give the fixture pose; the drive offsets follow from it");
  home_->setSizePolicy(keep);
  home_->hide();
  commissioning_ = new QAction("Enter commissioning mode", this);
  commissioning_->setToolTip(
      "Commissioning mode caps each drive's command and the jog speeds at a share of their "
      "limits and refuses moves: for a newly wired robot's first power-up. At rest only.");
  estop_ = new QPushButton("E-STOP", this);
  estop_->setObjectName("estop");
  estop_->setMinimumHeight(64);
  estop_->setStyleSheet(
      "QPushButton#estop { background: #c62828; color: white; font-size: 20px; font-weight: bold;"
      " border: 3px solid #ffeb3b; border-radius: 6px; }"
      "QPushButton#estop:pressed { background: #8e0000; }");
  enable_->setToolTip("Switch the drives on and hold the current position");
  disable_->setToolTip("Switch the drives off (a controlled stop first if moving)");
  reset_->setToolTip("Clear a latched fault or e-stop; the drives stay off");
  estop_->setToolTip(
      "Emergency stop (Esc): controlled stop at maximum deceleration, then drives off; latched "
      "until Reset. Works from any dialog of this console.");
  // Nothing the operator clicks moves: what comes and goes (the recovery and Home buttons, a
  // fault's text) sits under the E-STOP, and the text has its lines reserved.
  auto* layout = new QGridLayout(this);
  layout->addWidget(state_, 0, 0, 1, 3);
  layout->addWidget(enable_, 1, 0);
  layout->addWidget(disable_, 1, 1);
  layout->addWidget(reset_, 1, 2);
  layout->addWidget(estop_, 2, 0, 1, 3);
  layout->addWidget(recovery_, 3, 0, 1, 2);
  layout->addWidget(home_, 3, 2);
  layout->addWidget(fault_, 4, 0, 1, 3);
  fault_->setObjectName("machineMessage");
  connect(enable_, &QPushButton::clicked, this,
          [this] { send(static_cast<int>(link::CommandType::kEnable)); });
  connect(disable_, &QPushButton::clicked, this,
          [this] { send(static_cast<int>(link::CommandType::kDisable)); });
  connect(reset_, &QPushButton::clicked, this,
          [this] { send(static_cast<int>(link::CommandType::kReset)); });
  connect(recovery_, &QPushButton::clicked, this, [this] {
    recovery_->hide();
    send(static_cast<int>(link::CommandType::kEnableRecovery));
  });
  connect(estop_, &QPushButton::clicked, this, &MachinePanel::estop);
  connect(home_, &QPushButton::clicked, this, &MachinePanel::openHomeDialog);
  connect(commissioning_, &QAction::triggered, this, [this] {
    link::Command c{};
    c.type = link::CommandType::kCommissioning;
    c.flags = rt_.status().commissioning > 0.0 ? 0 : 1;
    request(c);
  });
  connect(&rt_, &RtConnection::statusUpdated, this, &MachinePanel::refresh);
  connect(&rt_, &RtConnection::connectionChanged, this, &MachinePanel::refresh);
  refresh();
}

void MachinePanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  fitStateText();
}

void MachinePanel::fitStateText() {
  // Large, but whole: "DISABLED · NOT HOMED" was cut in DexTAR's narrower column. A long state
  // is set smaller, never below 60 % of the large size.
  const int room = state_->contentsRect().width();
  if (room <= 0 || (state_->text() == fitted_text_ && room == fitted_width_)) return;
  fitted_text_ = state_->text();
  fitted_width_ = room;
  QFont font = state_->font();
  font.setPointSizeF(state_point_size_);
  while (QFontMetricsF(font).horizontalAdvance(fitted_text_) > room &&
         font.pointSizeF() > 0.6 * state_point_size_)
    font.setPointSizeF(font.pointSizeF() - 0.5);
  if (font != state_->font()) state_->setFont(font);
}

QString MachinePanel::stateText() const {
  return state_->text();
}

QString MachinePanel::messageText() const {
  return fault_->text();
}

void MachinePanel::estop() {
  // From the input event itself, through the word that needs no slot and no reply.
  if (!rt_.estop()) showMessage("E-STOP: no nacelle-rt to reach", kProblemColour);
}

void MachinePanel::showMessage(const QString& text, const QColor& colour, Said said) {
  fault_->setColour(colour);
  fault_->setText(text);
  said_ = said;
}

void MachinePanel::clearMessage(Said said) {
  if (said_ != said) return;
  fault_->clear();
  said_ = Said::kNothing;
}

void MachinePanel::request(const link::Command& c, std::function<void(const link::Reply&)> then) {
  rt_.send(c, this, [this, then = std::move(then)](const link::Reply& r) {
    if (r.status != link::ReplyStatus::kAccepted) {
      showMessage(QString("refused: %1").arg(r.text), kProblemColour, Said::kRefusal);
      refused_in_ = rt_.status().state;
    } else {
      clearMessage(Said::kRefusal);
    }
    if (then) then(r);
  });
}

void MachinePanel::send(int type) {
  link::Command c{};
  c.type = static_cast<link::CommandType>(type);
  if (c.type != link::CommandType::kEnable) return request(c);
  request(c, [this](const link::Reply& r) {
    recovery_->setVisible(r.status == link::ReplyStatus::kRejected &&
                          r.reason == link::RejectReason::kLimit);
  });
}

void MachinePanel::openHomeDialog() {
  const link::HomingMethod method = rt_.status().homing;
  // A nacelle-rt started again on another config homes another way: a dialog for that.
  if (home_dialog_ != nullptr && home_dialog_->method() != method) {
    home_dialog_->deleteLater();
    home_dialog_ = nullptr;
  }
  if (home_dialog_ == nullptr) {
    home_dialog_ = new HomeDialog(robot_, method, this);
    connect(home_dialog_, &HomeDialog::homeRequested, this, &MachinePanel::home);
    connect(home_dialog_, &HomeDialog::homeOnSwitchesRequested, this,
            &MachinePanel::homeOnSwitches);
  }
  // Open already: what the operator typed stays.
  if (!home_dialog_->isVisible()) home_dialog_->setPose(rt_.status().pose);
  home_dialog_->show();
  home_dialog_->raise();
  home_dialog_->activateWindow();
}

void MachinePanel::home() {
  link::Command c{};
  c.type = link::CommandType::kHome;
  const std::array<double, 3> pose = home_dialog_->pose();
  for (int i = 0; i < 3; ++i) c.pose[i] = pose[static_cast<std::size_t>(i)];
  request(c, [this](const link::Reply& r) {
    if (home_dialog_ == nullptr) return;
    if (r.status != link::ReplyStatus::kAccepted)
      return home_dialog_->showReply(QString("refused: %1").arg(r.text), false);
    // Its work done: the reply ("at (x, y, θ), drive offsets moved by …") stays in the panel.
    showMessage(QString("homed %1").arg(r.text), kHomedColour);
    home_dialog_->close();
  });
}

void MachinePanel::homeOnSwitches() {
  link::Command c{};
  c.type = link::CommandType::kHome;
  c.flags = 1;
  request(c, [this](const link::Reply& r) {
    if (home_dialog_ == nullptr) return;
    if (r.status != link::ReplyStatus::kAccepted)
      return home_dialog_->showReply(QString("refused: %1").arg(r.text), false);
    // A motion of seconds: the dialog stays, saying so, until the status reads homed.
    switch_homing_ = true;
    home_dialog_->showReply("homing: motor 1, then motor 2, then the final move…", true);
    showMessage("homing on the switches…", kHomedColour);
  });
}

void MachinePanel::refresh() {
  const bool up = rt_.connected();
  const link::Status& s = rt_.status();
  const link::MachineState state = s.state;
  // By MachineState: disabled, enabled, moving, stopping, fault, e-stop.
  static const char* kColours[] = {"#9e9e9e", "#66bb6a", "#42a5f5",
                                   "#ffa726", "#ef5350", "#ff1744"};
  if (!up) {
    state_->setText("RT LOST");
    restyle(state_, "color: #ef5350;");
  } else {
    const auto index = std::min<std::size_t>(static_cast<std::size_t>(state), 5);
    QString text = QString::fromLatin1(link::stateName(state).data()).toUpper();
    if (state == link::MachineState::kEstop)
      text = s.motion == link::MotionKind::kStop ? "E-STOP (stopping)" : "E-STOP LATCHED";
    else if (s.recovery != 0)
      text += " · LIMIT RECOVERY";
    // One mark fits the label: limit recovery, the shorter-lived, wins; the status bar says
    // NOT HOMED whatever else holds.
    else if (s.homed == 0)
      text += " · NOT HOMED";
    state_->setText(text);
    restyle(state_, QString("color: %1;").arg(kColours[index]));
    state_->setToolTip(
        state == link::MachineState::kEstop
            ? QString("latched by %1; Reset to leave it")
                  .arg(QString::fromStdString(link::estopSourceText(s)))
        : s.recovery != 0 ? QString("enabled beyond a soft limit: only slow jogs back inside")
        : s.homed == 0 && s.homing == link::HomingMethod::kSwitches
            ? QString("not homed: slow drive jogs only, no moves; enable, then Home… on the "
                      "switches")
        : s.homed == 0
            ? QString("not homed: slow drive jogs only, no moves; with the drives off, put the "
                      "robot at its fixture and Home…")
            : QString());
    if (s.fault[0])
      showMessage(QString("fault: %1").arg(s.fault), kProblemColour, Said::kFault);
    else
      clearMessage(Said::kFault);
    // A refusal says why the machine could not do something in the state it was in: once
    // the state has changed it is no longer true.
    if (state != refused_in_) clearMessage(Said::kRefusal);
  }
  enable_->setEnabled(up && state == link::MachineState::kDisabled);
  if (state != link::MachineState::kDisabled) recovery_->hide();
  disable_->setEnabled(up && state != link::MachineState::kDisabled &&
                       state != link::MachineState::kFault && state != link::MachineState::kEstop);
  reset_->setEnabled(
      up && (state == link::MachineState::kFault ||
             (state == link::MachineState::kEstop && s.motion != link::MotionKind::kStop)));
  estop_->setEnabled(true);  // always: it reaches any nacelle-rt of this name, attached or not
  fitStateText();
  const bool unhomed = up && s.homed == 0;
  home_->setVisible(unhomed);
  // Homed meanwhile (by nacelle-ctl, say): nothing is left to type.
  if (up && s.homed != 0 && home_dialog_ != nullptr && home_dialog_->isVisible())
    home_dialog_->close();
  if (switch_homing_ && up && s.homed != 0) {
    switch_homing_ = false;
    showMessage("homed on the switches", kHomedColour);
  } else if (switch_homing_ &&
             (!up || state == link::MachineState::kFault || state == link::MachineState::kEstop ||
              state == link::MachineState::kDisabled)) {
    // The fault's own text takes the line; the dialog says the homing did not end.
    switch_homing_ = false;
    if (home_dialog_ != nullptr)
      home_dialog_->showReply("switch homing did not end: not homed", false);
  }
  const bool commissioning = s.commissioning > 0.0;
  commissioning_->setText(commissioning ? "Leave commissioning mode (full limits)"
                                        : "Enter commissioning mode");
  commissioning_->setEnabled(up && state != link::MachineState::kMoving &&
                             state != link::MachineState::kStopping);
}

}  // namespace nacelle::ui
