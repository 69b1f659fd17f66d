// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/home_dialog.hpp"

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>
#include <numbers>

#include "panels/value_field.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

HomeDialog::HomeDialog(const RobotTerms& robot, link::HomingMethod method, QWidget* parent)
    : QDialog(parent), method_(method) {
  const bool switches = method == link::HomingMethod::kSwitches;
  setObjectName("homeDialog");
  setWindowTitle(switches ? "Home on the switches" : "Home by reference pose");
  // Not modal, not even to its window: the E-STOP and Esc must keep working while it is open.
  setWindowModality(Qt::NonModal);
  setModal(false);
  auto* how = new QLabel(
      switches
          ? "Enable the motors. Each motor in turn then searches for its home switch (at most a "
            "fifth of its torque), backs off slowly until it releases (and on to its index "
            "pulse where the config says so); then the robot moves to its reference point. "
            "Abort or E-STOP stops it at any time."
          : QString("Put the robot at its fixture with the %1 off, enter the fixture %2, Home.")
                .arg(robot.drives, robot.pose),
      this);
  how->setWordWrap(true);
  auto* form = new QFormLayout;
  if (!switches) {
    // The pose's own units, as the robot config's reference_pose and nacelle-ctl home take it.
    // The range is the config's; whether the fixture is reachable is nacelle-rt's to say.
    fields_[0] = new ValueField("x", "m", -10.0, 10.0, 4, this);
    fields_[1] = new ValueField("y", "m", -10.0, 10.0, 4, this);
    if (robot.rotates)
      fields_[2] = new ValueField("θ", "rad", -2 * std::numbers::pi, 2 * std::numbers::pi, 4, this);
    const char* names[3] = {"fixture x", "fixture y", "fixture θ"};
    for (int i = 0; i < 3; ++i) {
      if (fields_[i] == nullptr) continue;
      fields_[i]->setObjectName(QString("homePose%1").arg(i));
      fields_[i]->setSingleStep(0.001);
      form->addRow(names[i], fields_[i]);
    }
  }
  home_ = new QPushButton(switches ? "Home on switches" : "Home", this);
  home_->setObjectName(switches ? "homeSwitchesButton" : "homeButton");
  home_->setToolTip(switches
                        ? "Motors enabled and at rest: motor 1, then motor 2, then the final move"
                        : "The drive offsets follow from this pose's inverse kinematics; drives "
                          "off only");
  home_->setDefault(true);
  auto* buttons = new QDialogButtonBox(this);
  buttons->addButton(home_, QDialogButtonBox::AcceptRole);
  buttons->addButton(QDialogButtonBox::Close);
  // Two lines for a refusal's reason, reserved: the buttons stay where they are. Not logged
  // from here: the Machine panel's line says it too, and that one goes to the event log.
  reply_ = new MessageLine(2, this, false);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(how);
  layout->addLayout(form);
  layout->addWidget(reply_);
  layout->addWidget(buttons);
  // The button box would accept() and close on Home; whether it closes is the reply's to say.
  connect(home_, &QPushButton::clicked, this, &HomeDialog::onHome);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
  setMinimumWidth(switches ? 420 : 340);
}

void HomeDialog::setPose(const double (&pose)[3]) {
  for (int i = 0; i < 3; ++i)
    if (fields_[i] != nullptr) fields_[i]->setValue(pose[i]);
  reply_->clear();
}

std::array<double, 3> HomeDialog::pose() const {
  std::array<double, 3> p{};
  for (std::size_t i = 0; i < 3; ++i) p[i] = fields_[i] != nullptr ? fields_[i]->value() : 0.0;
  return p;
}

void HomeDialog::showReply(const QString& text, bool accepted) {
  reply_->setTone(accepted ? MessageLine::Tone::kGood : MessageLine::Tone::kWarning);
  reply_->setText(text);
}

QString HomeDialog::replyText() const {
  return reply_->text();
}

void HomeDialog::onHome() {
  if (method_ == link::HomingMethod::kSwitches) {
    emit homeOnSwitchesRequested();
    return;
  }
  for (const ValueField* f : fields_)
    if (f != nullptr && !f->acceptable()) return showReply(f->problem(), false);
  emit homeRequested();
}

}  // namespace nacelle::ui
