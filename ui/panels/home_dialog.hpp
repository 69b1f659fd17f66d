// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Homing, as the robot config's hardware.homing has it. By reference pose: the operator puts
// the robot at its fixture with the drives off and types the fixture's pose. On switches
// (DexTAR): enabled, one button starts LinuxCNC's sequence, a motor at a time, then the final
// move to the reference point. The Machine panel sends it (kHome) and says what came back.
// Modeless, like every dialog of the console: the E-STOP stays in reach. GUI thread.

#include <QDialog>
#include <array>

#include "link/link_layout.hpp"
#include "panels/robot_terms.hpp"

class QPushButton;

namespace nacelle::ui {

class MessageLine;
class ValueField;

class HomeDialog : public QDialog {
  Q_OBJECT

 public:
  /// By reference pose ARCHI asks x, y, θ and DexTAR x, y; on switches it asks nothing.
  HomeDialog(const RobotTerms& robot, link::HomingMethod method, QWidget* parent = nullptr);

  link::HomingMethod method() const { return method_; }

  /// Fills the fields with `pose` (m, m, rad): where the machine estimates the robot, which
  /// before homing is its reference pose.
  void setPose(const double (&pose)[3]);
  /// The fixture pose typed (m, m, rad); θ is 0 for DexTAR.
  std::array<double, 3> pose() const;
  /// Field `i` (0 x, 1 y, 2 θ); null for DexTAR's θ and on switches.
  ValueField* field(int i) const { return fields_[static_cast<std::size_t>(i)]; }
  QPushButton* homeButton() const { return home_; }
  /// What the last Home got (the refusal stays here as well as in the Machine panel).
  void showReply(const QString& text, bool accepted);
  QString replyText() const;

 signals:
  /// Home was pressed with every field in range: the panel sends pose().
  void homeRequested();
  /// Home on switches was pressed.
  void homeOnSwitchesRequested();

 private:
  void onHome();

  link::HomingMethod method_;
  std::array<ValueField*, 3> fields_{};
  QPushButton* home_;
  MessageLine* reply_;
};

}  // namespace nacelle::ui
