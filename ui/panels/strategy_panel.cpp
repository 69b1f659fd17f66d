// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/strategy_panel.hpp"

#include <QButtonGroup>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QRadioButton>

#include "connection/rt_connection.hpp"
#include "link/command_names.hpp"
#include "panels/value_field.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

StrategyPanel::StrategyPanel(RtConnection& rt, QWidget* parent) : QWidget(parent), rt_(rt) {
  auto* form = new QFormLayout(this);
  group_ = new QButtonGroup(this);
  const char* names[3] = {"two-arm like", "minimum 2-norm", "minimum ∞-norm"};
  const char* tips[3] = {"Cancels the nacelle's static compression (plus the preload below)",
                         "Least Euclidean norm of the four drive forces",
                         "Least largest drive force: the drives reach their limit last"};
  for (int i = 0; i < 3; ++i) {
    auto* b = new QRadioButton(names[i], this);
    b->setToolTip(tips[i]);
    group_->addButton(b, i);
    form->addRow(b);
  }
  group_->button(1)->setChecked(true);
  blend_ = new ValueField("blend", "s", 0.0, 2.0, 3, this);
  blend_->setValue(0.05);
  blend_->setToolTip("A switch while moving blends the forces over this time");
  // ±300 N: nacelle-rt's default limit (max_preload); a smaller configured one refuses too.
  preload_ = new ValueField("preload", "N", -300.0, 300.0, 1, this);
  preload_->setToolTip("Two-arm compression preload c: (f1 − f2)·u = c; sent on Enter");
  form->addRow("blend", blend_);
  form->addRow("preload", preload_);
  in_use_ = new QLabel(this);
  in_use_->setObjectName("strategyInUse");
  in_use_->setToolTip("What nacelle-rt runs now");
  form->addRow("in use", in_use_);
  message_ = new MessageLine(2, this);
  form->addRow(message_);
  connect(group_, &QButtonGroup::idClicked, this, [this](int id) { select(id); });
  connect(preload_, &QDoubleSpinBox::editingFinished, this, [this] {
    if (!preload_->acceptable()) {
      message_->setText(QString("refused: %1").arg(preload_->problem()));
      return;
    }
    if (preload_->value() == rt_.setting("preload")) return;  // nothing new to send
    const link::Command c = link::settingsCommand({{"preload", preload_->value()}});
    rt_.send(c, this, [this](const link::Reply& r) {
      message_->setText(r.status == link::ReplyStatus::kAccepted
                            ? QString()
                            : QString("refused: %1").arg(r.text));
    });
  });
  connect(&rt_, &RtConnection::statusUpdated, this, [this] {
    static const char* kNames[3] = {"two-arm like", "minimum 2-norm", "minimum ∞-norm"};
    const double strategy = rt_.setting("strategy");
    const int current = strategy >= 0.0 && strategy <= 2.0 ? static_cast<int>(strategy) : -1;
    const QString in_use = QString("%1, preload %2 N")
                               .arg(current >= 0 ? kNames[current] : "?")
                               .arg(rt_.setting("preload"), 0, 'f', 1);
    if (in_use_->text() != in_use) in_use_->setText(in_use);
    if (group_->checkedId() != current && current >= 0) group_->button(current)->setChecked(true);
  });
}

QDoubleSpinBox* StrategyPanel::preloadBox() const {
  return preload_;
}

QString StrategyPanel::message() const {
  return message_->text();
}

QString StrategyPanel::inUse() const {
  return in_use_->text();
}

void StrategyPanel::select(int strategy) {
  if (!blend_->acceptable()) {
    message_->setText(QString("refused: %1").arg(blend_->problem()));
    return;
  }
  const link::Command c =
      link::settingsCommand({{"strategy", static_cast<double>(strategy)}}, blend_->value());
  rt_.send(c, this, [this](const link::Reply& r) {
    message_->setText(
        r.status == link::ReplyStatus::kAccepted ? QString() : QString("refused: %1").arg(r.text));
  });
}

}  // namespace nacelle::ui
