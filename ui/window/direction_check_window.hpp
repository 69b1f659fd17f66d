// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Machine → Direction check…: a newly wired robot's drive directions, checked by hand with the
// drives off. One row per drive says what to push (turn), the measured position, its change
// since the window opened and whether it grew. It pulls the telemetry model's newest sample on
// a timer while shown, as every live view does; nacelle-rt publishes telemetry in every state,
// drives off included. Modeless: the E-STOP stays in reach. GUI thread.

#include <QDialog>
#include <cstdint>

#include "model/direction_check.hpp"
#include "panels/robot_terms.hpp"

class QLabel;
class QPushButton;
class QTableWidget;
class QTimer;

namespace nacelle::ui {

class RtConnection;
class TelemetryModel;

class DirectionCheckWindow : public QDialog {
  Q_OBJECT

 public:
  DirectionCheckWindow(const RtConnection& rt, const TelemetryModel& telemetry,
                       const RobotTerms& robot, QWidget* parent = nullptr);

  /// Columns of table().
  enum Column { kDrive, kInstruction, kPosition, kChange, kMark, kColumns };
  QTableWidget* table() const { return table_; }
  const DirectionCheck& check() const { return check_; }
  /// Every change back to 0 and every mark cleared, from the next sample.
  QPushButton* startAgainButton() const { return start_again_; }
  /// What the window says of the drives' state and the estimated pose.
  QString stateText() const;
  QString poseText() const;

  /// What a row says for a mark: "grows ✓", "shrinks ✗ — …", or that it has not moved yet.
  static QString markText(DirectionMark mark);

 protected:
  void showEvent(QShowEvent* event) override;
  void hideEvent(QHideEvent* event) override;

 private:
  /// One timer tick: the newest sample into the check, the check into the table.
  void pull();
  /// From the first sample after `after_cycle` (0: the next one).
  void startAgain(std::uint64_t after_cycle);

  const RtConnection& rt_;
  const TelemetryModel& telemetry_;
  RobotTerms robot_;
  DirectionCheck check_;
  QTableWidget* table_;
  QLabel* state_;
  QLabel* pose_;
  QPushButton* start_again_;
  QTimer* timer_;
  std::uint64_t last_cycle_ = 0;  ///< of the sample last read: only new ones count
  std::uint64_t start_after_cycle_ = 0;
  std::uint32_t homed_ = 1;  ///< as last seen: a homing moves every offset at once
};

}  // namespace nacelle::ui
