#include "panels/strategy_panel.hpp"

#include <QButtonGroup>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QRadioButton>

#include "connection/rt_connection.hpp"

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
  blend_ = new QDoubleSpinBox(this);
  blend_->setRange(0.0, 2.0);
  blend_->setValue(0.05);
  blend_->setSuffix(" s");
  blend_->setToolTip("A switch while moving blends the forces over this time");
  preload_ = new QDoubleSpinBox(this);
  preload_->setRange(-300.0, 300.0);
  preload_->setSuffix(" N");
  preload_->setToolTip("Two-arm compression preload c: (f1 − f2)·u = c");
  form->addRow("blend", blend_);
  form->addRow("preload", preload_);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  form->addRow(message_);
  connect(group_, &QButtonGroup::idClicked, this, [this](int id) { select(id); });
  connect(preload_, &QDoubleSpinBox::editingFinished, this, [this] {
    link::Command c{};
    c.type = link::CommandType::kSetPreload;
    c.preload = preload_->value();
    const link::Reply r = rt_.request(c);
    message_->setText(
        r.status == link::ReplyStatus::kAccepted ? QString() : QString("refused: %1").arg(r.text));
  });
  connect(&rt_, &RtConnection::statusUpdated, this, [this] {
    const int current = static_cast<int>(rt_.status().strategy);
    if (group_->checkedId() != current && current >= 0 && current < 3)
      group_->button(current)->setChecked(true);
  });
}

bool StrategyPanel::select(int strategy) {
  link::Command c{};
  c.type = link::CommandType::kSetStrategy;
  c.strategy = strategy;
  c.blend_time = blend_->value();
  const link::Reply r = rt_.request(c);
  const bool ok = r.status == link::ReplyStatus::kAccepted;
  message_->setText(ok ? QString() : QString("refused: %1").arg(r.text));
  return ok;
}

}  // namespace nacelle::ui
