// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Homing by reference pose (hardware.homing: reference-pose): the operator puts the robot at
// its fixture with the drives off and types the fixture's pose; the Machine panel sends it
// (kHome) and says what came back. Modeless, like every dialog of the console: the E-STOP
// stays in reach. GUI thread.

#include <QDialog>
#include <array>

#include "link/link_layout.hpp"

class QPushButton;

namespace nacelle::ui {

class MessageLine;
class ValueField;

class HomeDialog : public QDialog {
  Q_OBJECT

 public:
  /// ARCHI asks x, y, θ; DexTAR x, y.
  explicit HomeDialog(link::RobotKind robot, QWidget* parent = nullptr);

  /// Fills the fields with `pose` (m, m, rad): where the machine estimates the robot, which
  /// before homing is its reference pose.
  void setPose(const double (&pose)[3]);
  /// The fixture pose typed (m, m, rad); θ is 0 for DexTAR.
  std::array<double, 3> pose() const;
  /// Field `i` (0 x, 1 y, 2 θ); null for DexTAR's θ.
  ValueField* field(int i) const { return fields_[static_cast<std::size_t>(i)]; }
  QPushButton* homeButton() const { return home_; }
  /// What the last Home got (the refusal stays here as well as in the Machine panel).
  void showReply(const QString& text, bool accepted);
  QString replyText() const;

 signals:
  /// Home was pressed with every field in range: the panel sends pose().
  void homeRequested();

 private:
  void onHome();

  std::array<ValueField*, 3> fields_{};
  QPushButton* home_;
  MessageLine* reply_;
};

}  // namespace nacelle::ui
