// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A move to a goal pose for a robot module: a field for each coordinate the robot has (those of
// x, y and θ it declares as jog axes), the duration and the profile; Move and Abort. nacelle-rt
// checks the move along its whole path and the panel shows why it refuses, then how the move
// ended. Nothing waits for nacelle-rt. GUI thread.

#include <QString>
#include <QWidget>
#include <cstdint>
#include <vector>

class QComboBox;
class QPushButton;

namespace nacelle::ui {

class MessageLine;
class RtConnection;
class ValueField;

class MovePanel : public QWidget {
  Q_OBJECT

 public:
  /// `coordinates`: of 0 x, 1 y, 2 θ, those the robot has; the others stay where the robot is.
  MovePanel(RtConnection& rt, const std::vector<int>& coordinates, QWidget* parent = nullptr);

  /// Sends the move to the goal; the reply comes later ("moving", or "refused: why").
  void run();
  /// The goal field of a coordinate (0 x, 1 y, 2 θ); null for one the robot does not have.
  ValueField* goal(int coordinate) const { return goal_[coordinate]; }
  ValueField* duration() const { return duration_; }
  QString message() const;

 private:
  void say(const QString& text, bool warning);
  void onStatus();

  RtConnection& rt_;
  ValueField* goal_[3] = {};
  ValueField* duration_;
  QComboBox* profile_;
  QPushButton *move_, *abort_;
  MessageLine* message_;
  std::uint64_t running_id_ = 0;  ///< the move "moving" speaks of, 0 none
  int refused_in_ = -1;           ///< the machine state a shown refusal was true in, -1 none
};

}  // namespace nacelle::ui
