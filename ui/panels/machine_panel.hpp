// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Machine control: Enable, Disable, Reset and a large E-stop; the state and any fault reason
// always in view. A robot homed by reference pose has Home… while it is not homed, and the
// panel enters and leaves commissioning mode (its action sits in the Machine menu). GUI thread.

#include <QWidget>
#include <functional>

#include "link/link_layout.hpp"
#include "panels/robot_terms.hpp"

class QAction;
class QLabel;
class QPushButton;

namespace nacelle::ui {

class HomeDialog;
class RtConnection;

class MachinePanel : public QWidget {
  Q_OBJECT

 public:
  /// `robot`: what the Home dialog asks for (ARCHI x, y, θ; DexTAR x, y).
  explicit MachinePanel(RtConnection& rt, const RobotTerms& robot, QWidget* parent = nullptr);

  QPushButton* enableButton() const { return enable_; }
  QPushButton* disableButton() const { return disable_; }
  QPushButton* resetButton() const { return reset_; }
  QPushButton* estopButton() const { return estop_; }
  /// Opens the Home dialog; shown only while the machine is not homed.
  QPushButton* homeButton() const { return home_; }
  /// The Home dialog, null until Home… was first pressed.
  HomeDialog* homeDialog() const { return home_dialog_; }
  /// Enters or leaves commissioning mode, its text saying which; for the Machine menu.
  QAction* commissioningAction() const { return commissioning_; }
  QString stateText() const;
  /// The fault or refusal shown under the E-STOP, empty when none.
  QString messageText() const;

 public slots:
  void estop();
  /// Opens the Home dialog (or brings it forward), filled with the pose the machine estimates.
  void openHomeDialog();

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void refresh();
  /// The state's text in its large font, or smaller where the column is too narrow for it.
  void fitStateText();
  void send(int type);
  /// Sends `c` and shows a refusal; returns the reply.
  /// Sends `c`; its refusal shows in the panel, and `then` gets the reply when it comes.
  void request(const link::Command& c, std::function<void(const link::Reply&)> then = {});
  /// Sends the Home dialog's pose; the reply goes to the message line and the dialog.
  void home();
  /// Starts the switch homing (kHome, flags 1); the dialog stays open until homed.
  void homeOnSwitches();
  /// What the message line says, kept here (not read back from its text): a refusal is true
  /// only in the state it was said in, a fault's line only while the fault is latched.
  enum class Said { kNothing, kNote, kRefusal, kFault };
  void showMessage(const QString& text, const QColor& colour, Said said = Said::kNote);
  void clearMessage(Said said);

  RtConnection& rt_;
  QLabel* state_;
  double state_point_size_ = 0.0;  ///< the large size the state is shown in where it fits
  QString fitted_text_;            ///< what fitStateText() last fitted, at this width
  int fitted_width_ = 0;
  class MessageLine* fault_;
  link::MachineState refused_in_ = link::MachineState::kDisabled;  ///< state of the last refusal
  Said said_ = Said::kNothing;
  QPushButton *enable_, *disable_, *reset_, *estop_;
  QPushButton* recovery_;  ///< shown once an enable is refused beyond a soft limit
  QPushButton* home_;      ///< shown while not homed
  QAction* commissioning_;
  RobotTerms robot_;
  HomeDialog* home_dialog_ = nullptr;
  bool switch_homing_ = false;  ///< a switch homing this panel started has not ended
};

}  // namespace nacelle::ui
