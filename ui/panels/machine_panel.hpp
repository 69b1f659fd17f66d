// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Machine control: Enable, Disable, Reset and a large E-stop; the state and any fault reason
// always in view. GUI thread.

#include <QWidget>

#include "link/link_layout.hpp"

class QLabel;
class QPushButton;

namespace nacelle::ui {

class RtConnection;

class MachinePanel : public QWidget {
  Q_OBJECT

 public:
  explicit MachinePanel(RtConnection& rt, QWidget* parent = nullptr);

  QPushButton* enableButton() const { return enable_; }
  QPushButton* disableButton() const { return disable_; }
  QPushButton* resetButton() const { return reset_; }
  QPushButton* estopButton() const { return estop_; }
  QString stateText() const;
  /// The fault or refusal shown under the E-STOP, empty when none.
  QString messageText() const;

 public slots:
  void estop();

 private:
  void refresh();
  void send(int type);

  RtConnection& rt_;
  QLabel* state_;
  class MessageLine* fault_;
  link::MachineState refused_in_ = link::MachineState::kDisabled;  ///< state of the last refusal
  QPushButton *enable_, *disable_, *reset_, *estop_;
  QPushButton* recovery_;  ///< shown once an enable is refused beyond a soft limit
};

}  // namespace nacelle::ui
