// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/dextar_panel.hpp"

#include <algorithm>
#include <cmath>

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVariant>

#include "connection/rt_connection.hpp"
#include "link/command_names.hpp"
#include "panels/value_field.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

DextarPanel::DextarPanel(RtConnection& rt, QWidget* parent) : QWidget(parent), rt_(rt) {
  auto* form = new QFormLayout(this);
  // Short texts, rows that fit the left column of a 1366-pixel screen: a longer row put Abort
  // behind a horizontal scroll bar.
  crossing_ = new QPushButton("Run crossing (0.8 s)", this);
  crossing_->setToolTip(
      "The paper's scenario, P0 → Pf → P0: from (0, 0.15) down through the Type 2 singularity "
      "at 0.3 s to (0, 0.02) and back through it at 0.5 s; an approach to P0 first if needed");
  auto* abort = new QPushButton("Abort", this);
  abort->setToolTip("Controlled stop, then hold");
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(crossing_, 1);
  buttons->addWidget(abort);
  form->addRow(buttons);
  state_ = new QLabel(this);
  // Two lines, always: a text that wrapped onto more or fewer lines as its numbers changed
  // would move every button under it.
  state_->setWordWrap(true);
  state_->setMinimumHeight(2 * state_->fontMetrics().lineSpacing());
  state_->setToolTip("The RT's tracked assembly mode and current blend settings");
  form->addRow(state_);

  epsilon_ = new ValueField("ε", "", 0.005, 0.5, 3, this);
  epsilon_->setSingleStep(0.005);
  epsilon_->setValue(0.05);
  epsilon_->setToolTip("ε: below |δ| = ε the controller uses τ* = Gτ′ alone");
  alpha_ = new ValueField("α", "", 1.1, 20.0, 2, this);
  alpha_->setValue(4.0);
  alpha_->setToolTip("α: from |δ| = αε on, the general computed-torque model alone");
  auto* blend = new QPushButton("Apply blend", this);
  blend->setToolTip("Send ε and α (refused while moving)");
  form->addRow("ε", epsilon_);
  form->addRow("α", alpha_);
  form->addRow(blend);

  auto* eta_row = new QHBoxLayout;
  for (int i = 0; i < 2; ++i) {
    eta_[i] = new ValueField(QString("η%1").arg(i + 1), "N·m", -4.0, 4.0, 2, this);
    eta_[i]->setSingleStep(0.5);
    eta_[i]->setToolTip(QString("η%1: overconstraint torque on motor %1 (eq. 12)").arg(i + 1));
    eta_row->addWidget(eta_[i]);
  }
  auto* revert = new QPushButton("Revert", this);
  revert->setToolTip("Forget the edits not applied: show what nacelle-rt runs");
  auto* eta = new QPushButton("Apply η", this);
  eta->setToolTip(
      "0, 0 cancels the overconstraint (the paper's controller); the paper's "
      "blocking experiment used (−2, 2)");
  form->addRow("η", eta_row);
  auto* eta_buttons = new QHBoxLayout;
  eta_buttons->addWidget(eta);
  eta_buttons->addWidget(revert);
  form->addRow(eta_buttons);
  connect(revert, &QPushButton::clicked, this, [this] {
    for (QDoubleSpinBox* box : {epsilon_, alpha_, eta_[0], eta_[1]}) markEdited(box, false);
  });
  // An edit is the operator's until applied or reverted: the 50 Hz status must not undo it.
  for (QDoubleSpinBox* box : {epsilon_, alpha_, eta_[0], eta_[1]})
    connect(box, &QDoubleSpinBox::valueChanged, this, [this, box] {
      if (!following_) markEdited(box, true);
    });
  message_ = new MessageLine(2, this);
  form->addRow(message_);

  connect(crossing_, &QPushButton::clicked, this, [this] { runCrossing(); });
  connect(abort, &QPushButton::clicked, this, [this] {
    link::Command c{};
    c.type = link::CommandType::kAbort;
    rt_.send(c);
  });
  connect(blend, &QPushButton::clicked, this, [this] { applyBlend(); });
  connect(eta, &QPushButton::clicked, this, [this] { applyOverconstraint(); });
  connect(&rt_, &RtConnection::statusUpdated, this, [this] {
    // nacelle-rt's settings are channels of its telemetry; NaN until it has published one.
    const double epsilon = rt_.setting("epsilon"), alpha = rt_.setting("alpha");
    const double running_eta[2] = {rt_.setting("eta1"), rt_.setting("eta2")};
    state_->setText(QString("assembly mode %1\nε %2   α %3   η (%4, %5) N·m")
                        .arg(rt_.setting("assembly_mode") < 0.0 ? "−1" : "+1")
                        .arg(epsilon, 0, 'f', 3)
                        .arg(alpha, 0, 'f', 1)
                        .arg(running_eta[0], 0, 'f', 1)
                        .arg(running_eta[1], 0, 'f', 1));
    // Follow what the RT runs (another client may have changed it) unless edited here.
    if (std::isfinite(epsilon) && epsilon != 0.0) follow(epsilon_, epsilon);
    if (std::isfinite(alpha) && alpha != 0.0) follow(alpha_, alpha);
    for (int i = 0; i < 2; ++i)
      if (std::isfinite(running_eta[i])) follow(eta_[i], running_eta[i]);
    // "crossing: accepted" is true only while it runs: then say how it ended.
    if (const std::uint32_t ended = rt_.motionEnded(crossing_id_);
        ended != link::MotionResult::kRunning) {
      static const char* kEnded[] = {"", "done: crossed and back at P0", "stopped",
                                     "ended by a fault"};
      message_->setText(QString("crossing %1").arg(kEnded[std::min<std::uint32_t>(ended, 3)]));
      message_->setTone(ended == link::MotionResult::kDone ? MessageLine::Tone::kGood
                                                           : MessageLine::Tone::kError);
      crossing_id_ = 0;
    }
  });
}

bool DextarPanel::edited(const QDoubleSpinBox* box) const {
  return box->property("edited").toBool();
}

void DextarPanel::markEdited(QDoubleSpinBox* box, bool edited) {
  if (this->edited(box) == edited) return;
  // Amber while it holds a value nacelle-rt does not run yet.
  static_cast<ValueField*>(box)->setEdited(edited);
}

void DextarPanel::follow(QDoubleSpinBox* box, double value) {
  if (edited(box) || box->hasFocus() || box->value() == value) return;
  following_ = true;
  box->setValue(value);
  following_ = false;
}

bool DextarPanel::report(const char* what, bool accepted, const char* text) {
  message_->setText(accepted ? QString("%1: accepted").arg(what)
                             : QString("%1 refused: %2").arg(what, text));
  message_->setTone(accepted ? MessageLine::Tone::kPlain : MessageLine::Tone::kError);
  return accepted;
}

void DextarPanel::runCrossing() {
  const link::Command c = link::presetCommand("dextar-crossing");
  rt_.send(
      c, this,
      [this](const link::Reply& r) {
        crossing_id_ = r.status == link::ReplyStatus::kAccepted ? r.command_id : 0;
        report("crossing", r.status == link::ReplyStatus::kAccepted, r.text);
      },
      2000);
}

bool DextarPanel::refuseOutOfRange(const char* what, std::initializer_list<ValueField*> fields) {
  for (ValueField* f : fields) {
    if (f->acceptable()) continue;
    message_->setText(QString("%1 refused: %2").arg(what, f->problem()));
    message_->setTone(MessageLine::Tone::kError);
    return true;
  }
  return false;
}

void DextarPanel::applyBlend() {
  if (refuseOutOfRange("blend", {epsilon_, alpha_})) return;
  const link::Command c =
      link::settingsCommand({{"epsilon", epsilon_->value()}, {"alpha", alpha_->value()}});
  rt_.send(c, this, [this](const link::Reply& r) {
    if (r.status == link::ReplyStatus::kAccepted)
      for (QDoubleSpinBox* box : {epsilon_, alpha_}) markEdited(box, false);
    report("blend", r.status == link::ReplyStatus::kAccepted, r.text);
  });
}

void DextarPanel::applyOverconstraint() {
  if (refuseOutOfRange("η", {eta_[0], eta_[1]})) return;
  const link::Command c =
      link::settingsCommand({{"eta1", eta_[0]->value()}, {"eta2", eta_[1]->value()}});
  rt_.send(c, this, [this](const link::Reply& r) {
    if (r.status == link::ReplyStatus::kAccepted)
      for (QDoubleSpinBox* box : eta_) markEdited(box, false);
    report("η", r.status == link::ReplyStatus::kAccepted, r.text);
  });
}

QString DextarPanel::message() const {
  return message_->text();
}

}  // namespace nacelle::ui
