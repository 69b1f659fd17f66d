// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Trajectories: the paper's presets, or a goal pose with duration and profile; run, abort,
// loop. nacelle-rt checks every move along its whole path and the reason of a refusal is shown.
// GUI thread.

#include <QWidget>

#include "robots/archi/archi_dynamics.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace nacelle::ui {

class RtConnection;

class TrajectoryPanel : public QWidget {
  Q_OBJECT

 public:
  TrajectoryPanel(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent = nullptr);

  /// Sends preset 0 (archi-paper) or 1 (archi-paper-return), or the move to the goal: nothing
  /// waits, lastMessage() says "running …" or "refused: why" when the reply comes.
  void runPreset(int preset);
  void runMove();
  /// Checks the goal move from the current pose here, as nacelle-rt will before it runs it,
  /// and shows the verdict; true if it is within every limit.
  bool validate();
  QString lastMessage() const;
  /// The goal pose in the spin boxes (x m, y m, θ rad), as goalChanged() last gave it.
  archi::Pose goal() const;

 signals:
  /// Any goal spin box changed: the mechanism view previews where the move would end.
  void goalChanged(double x, double y, double theta);

 private:
  /// A refusal (a warning): true only in the state it was said in, and until the goal changes.
  void showRefusal(const QString& text);
  void showReply(bool accepted, const QString& text);
  void onStatus();

  RtConnection& rt_;
  QComboBox* preset_;
  QDoubleSpinBox* goal_[3];
  class ValueField* duration_;
  QComboBox* profile_;
  QCheckBox* loop_;
  class MessageLine* message_;
  int refused_in_ = -1;           ///< the machine state in which the message's refusal was true
  bool refusal_shown_ = false;    ///< the message is a refusal (cleared when no longer true)
  QString running_what_;          ///< what the motion running_id_ runs ("archi-paper", "move")
  std::uint64_t running_id_ = 0;  ///< the motion "running …" speaks of, 0 none
  QPushButton *run_preset_, *run_move_, *abort_, *validate_;
  archi::ArchiDynamics dynamics_;
  std::uint64_t last_motions_ = 0;
  int next_loop_preset_ = -1;
};

}  // namespace nacelle::ui
