// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Any robot's settings, by name: a field for each channel of kind kSetting that its nacelle-rt
// declares (the robot module's own, such as the linear axis's force_limit), showing what the
// newest sample says while it is not being edited. Apply sends every edited field in one
// kSetSettings, which the robot applies all or none; its refusal is shown as it says it.

#include <QString>
#include <QWidget>
#include <vector>

#include "link/channel_list.hpp"

class QDoubleSpinBox;
class QPushButton;

namespace nacelle::ui {

class MessageLine;
class RtConnection;

class SettingsPanel : public QWidget {
  Q_OBJECT
 public:
  SettingsPanel(RtConnection& rt, const std::vector<link::ChannelInfo>& channels,
                QWidget* parent = nullptr);

  /// The settings it has a field for, in the channel table's order.
  const std::vector<link::ChannelInfo>& settings() const { return settings_; }
  /// The field of setting `name`; null if the robot declares none of that name.
  QDoubleSpinBox* field(const QString& name) const;
  /// Sends the edited fields (nothing if none is).
  void apply();
  QString message() const;

 private:
  void showValues();

  RtConnection& rt_;
  std::vector<link::ChannelInfo> settings_;
  std::vector<QDoubleSpinBox*> fields_;
  std::vector<bool> edited_;
  QPushButton* apply_ = nullptr;
  MessageLine* message_ = nullptr;
};

}  // namespace nacelle::ui
