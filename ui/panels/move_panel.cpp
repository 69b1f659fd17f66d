// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/move_panel.hpp"

#include <QComboBox>
#include <QFormLayout>
#include <QPushButton>

#include "connection/rt_connection.hpp"
#include "link/link_names.hpp"
#include "panels/value_field.hpp"
#include "trajectory/motion_profile.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

MovePanel::MovePanel(RtConnection& rt, const std::vector<int>& coordinates, QWidget* parent)
    : QWidget(parent), rt_(rt) {
  auto* form = new QFormLayout(this);
  const char* names[3] = {"goal x", "goal y", "goal θ"};
  const char* units[3] = {"m", "m", "rad"};
  for (const int k : coordinates) {
    if (k < 0 || k > 2 || goal_[k] != nullptr) continue;
    // Wide enough for any robot of this size: nacelle-rt says what its own reach allows.
    goal_[k] =
        new ValueField(names[k], units[k], k == 2 ? -100.0 : -10.0, k == 2 ? 100.0 : 10.0, 4, this);
    goal_[k]->setSingleStep(0.01);
    form->addRow(names[k], goal_[k]);  // the field shows the unit
    // A refusal was said of the goal it had: an edit makes it stale.
    connect(goal_[k], &QDoubleSpinBox::valueChanged, this, [this] {
      if (refused_in_ >= 0) say(QString(), false);
    });
  }
  duration_ = new ValueField("duration", "s", 0.05, 600.0, 2, this);
  duration_->setValue(1.0);
  form->addRow("duration", duration_);
  profile_ = new QComboBox(this);
  for (const auto kind : {trajectory::ProfileKind::kSineRamp, trajectory::ProfileKind::kCycloidal,
                          trajectory::ProfileKind::kQuintic})
    profile_->addItem(
        QString::fromUtf8(trajectory::profileName(kind).data(),
                          static_cast<qsizetype>(trajectory::profileName(kind).size())),
        static_cast<int>(kind));
  form->addRow("profile", profile_);
  move_ = new QPushButton("Move to goal", this);
  move_->setToolTip("nacelle-rt checks the move along its whole path first, then runs it");
  abort_ = new QPushButton("Abort", this);
  abort_->setToolTip("Controlled stop of the move under way, then hold");
  form->addRow(move_, abort_);
  message_ = new MessageLine(2, this);
  form->addRow(message_);
  connect(move_, &QPushButton::clicked, this, &MovePanel::run);
  connect(abort_, &QPushButton::clicked, this, [this] {
    link::Command c{};
    c.type = link::CommandType::kAbort;
    rt_.send(c);
  });
  connect(&rt_, &RtConnection::statusUpdated, this, &MovePanel::onStatus);
  onStatus();
}

QString MovePanel::message() const {
  return message_->text();
}

void MovePanel::say(const QString& text, bool warning) {
  message_->setTone(warning ? MessageLine::Tone::kWarning : MessageLine::Tone::kPlain);
  message_->setText(text);
  refused_in_ = warning ? static_cast<int>(rt_.status().state) : -1;
}

void MovePanel::run() {
  for (ValueField* field : goal_)
    if (field != nullptr && !field->acceptable())
      return say(QString("refused: %1").arg(field->problem()), true);
  if (!duration_->acceptable()) return say(QString("refused: %1").arg(duration_->problem()), true);
  link::Command c{};
  c.type = link::CommandType::kMoveTo;
  const link::Status& s = rt_.status();
  for (int k = 0; k < 3; ++k) c.pose[k] = goal_[k] != nullptr ? goal_[k]->value() : s.pose[k];
  c.duration = duration_->value();
  c.profile = profile_->currentData().toInt();
  rt_.send(
      c, this,
      [this](const link::Reply& r) {
        const bool ok = r.status == link::ReplyStatus::kAccepted;
        say(ok ? QString("moving") : QString("refused: %1").arg(r.text), !ok);
        running_id_ = ok ? r.command_id : 0;
      },
      3000);
}

void MovePanel::onStatus() {
  const link::Status& s = rt_.status();
  move_->setEnabled(s.state == link::MachineState::kEnabled);
  abort_->setEnabled(s.state == link::MachineState::kMoving);
  // A refusal is true in the state it was said in (a move refused while another ran).
  if (refused_in_ >= 0 && static_cast<int>(s.state) != refused_in_) say(QString(), false);
  if (const std::uint32_t ended = rt_.motionEnded(running_id_);
      ended != link::MotionResult::kRunning) {
    const std::string_view result = link::motionResultName(ended);
    say(QString("move: %1")
            .arg(QString::fromUtf8(result.data(), static_cast<qsizetype>(result.size()))),
        ended != link::MotionResult::kDone);
    running_id_ = 0;
  }
}

}  // namespace nacelle::ui
