// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/settings_panel.hpp"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <cmath>

#include "connection/rt_connection.hpp"
#include "link/command_names.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

SettingsPanel::SettingsPanel(RtConnection& rt, const std::vector<link::ChannelInfo>& channels,
                             QWidget* parent)
    : QWidget(parent), rt_(rt) {
  auto* form = new QFormLayout(this);
  for (const link::ChannelInfo& c : channels)
    if (c.kind == link::ChannelKind::kSetting) settings_.push_back(c);
  if (settings_.empty()) form->addRow(new QLabel("This robot declares no setting.", this));
  for (const link::ChannelInfo& c : settings_) {
    auto* box = new QDoubleSpinBox(this);
    // The robot knows its ranges and refuses what is outside them, saying so: the field only
    // keeps a number a double holds.
    box->setRange(-1e9, 1e9);
    box->setDecimals(3);
    box->setKeyboardTracking(false);
    box->setObjectName(QString::fromStdString("setting_" + c.name));
    if (!c.unit.empty()) box->setSuffix(QString(" ") + QString::fromStdString(c.unit));
    const std::size_t index = fields_.size();
    connect(box, &QDoubleSpinBox::valueChanged, this, [this, index] {
      if (!edited_[index]) edited_[index] = true;
    });
    form->addRow(QString::fromStdString(c.name), box);
    fields_.push_back(box);
    edited_.push_back(false);
  }
  apply_ = new QPushButton("Apply", this);
  apply_->setToolTip("Send the edited settings together: the robot applies all or none");
  apply_->setEnabled(!settings_.empty());
  form->addRow(apply_);
  message_ = new MessageLine(2, this);
  form->addRow(message_);
  connect(apply_, &QPushButton::clicked, this, [this] { apply(); });
  connect(&rt_, &RtConnection::statusUpdated, this, [this] { showValues(); });
  showValues();
}

QDoubleSpinBox* SettingsPanel::field(const QString& name) const {
  for (std::size_t i = 0; i < settings_.size(); ++i)
    if (QString::fromStdString(settings_[i].name) == name) return fields_[i];
  return nullptr;
}

QString SettingsPanel::message() const {
  return message_->text();
}

void SettingsPanel::showValues() {
  for (std::size_t i = 0; i < settings_.size(); ++i) {
    if (edited_[i] || fields_[i]->hasFocus()) continue;
    const double v = rt_.setting(settings_[i].name);
    if (!std::isfinite(v) || fields_[i]->value() == v) continue;
    fields_[i]->blockSignals(true);  // what the robot says is no edit of the operator's
    fields_[i]->setValue(v);
    fields_[i]->blockSignals(false);
  }
}

void SettingsPanel::apply() {
  link::Command c = link::settingsCommand({});
  std::vector<std::size_t> sent;
  for (std::size_t i = 0; i < settings_.size() && c.setting_count < link::kMaxCommandSettings;
       ++i) {
    if (!edited_[i]) continue;
    link::setName(c.settings[c.setting_count].name, settings_[i].name);
    c.settings[c.setting_count].value = fields_[i]->value();
    ++c.setting_count;
    sent.push_back(i);
  }
  if (sent.empty()) {
    message_->setTone(MessageLine::Tone::kPlain);
    message_->setText("nothing edited to send");
    return;
  }
  rt_.send(c, this, [this, sent](const link::Reply& r) {
    const bool ok = r.status == link::ReplyStatus::kAccepted;
    if (ok)
      for (const std::size_t i : sent) edited_[i] = false;
    message_->setTone(ok ? MessageLine::Tone::kPlain : MessageLine::Tone::kError);
    message_->setText(ok ? QString("applied") : QString("refused: %1").arg(r.text));
    showValues();
  });
}

}  // namespace nacelle::ui
