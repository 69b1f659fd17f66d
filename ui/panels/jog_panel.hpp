// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Jog: press and hold a button (or an arrow key) to move an axis at the speed of the slider;
// the jog is refreshed every 50 ms while the press that started it is still held — the mouse
// button as the window system reports it, not a flag of ours — and stops on that button's
// release wherever the pointer is, on any other mouse release or key release, on focus loss,
// when the panel is hidden, and, in nacelle-rt, when the refreshes stop (dead-man).
// Incremental steps move by a fixed amount. GUI thread.

#include <QWidget>
#include <cstdint>

#include "link/link_layout.hpp"
#include "panels/jog_axes.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;

namespace nacelle::ui {

class RtConnection;

class JogPanel : public QWidget {
  Q_OBJECT

 public:
  /// The robot's jog axes (its layout's JogAxes).
  JogPanel(RtConnection& rt, const JogAxes& axes, QWidget* parent = nullptr);

  /// What holds a jog: the left mouse button on a jog button, or a key (the key jog of the
  /// window, which stops it on the key's release).
  enum class Hold { kMouse, kKey };
  /// Start jogging `axis` (0 x, 1 y, 2 θ, 3–6 drives) in `direction` (±1), held by `hold`;
  /// stop with stopJog().
  void startJog(int axis, int direction, Hold hold = Hold::kKey);
  void stopJog();
  bool jogging() const { return axis_ >= 0; }
  /// The robot has jog axis `axis` (θ: 2).
  bool hasAxis(int axis) const { return axes_.names[axis][0] != '\0'; }
  QPushButton* button(int axis, int direction) const;
  /// Axis `axis`'s speed at a full slider from now on (a robot module's, as its nacelle-rt
  /// declares it); a speed not finite and positive is ignored.
  void setTopSpeed(int axis, double speed);
  double topSpeed(int axis) const { return axes_.max_speed[axis]; }
  /// The jog speed slider, 1–100 % of the axis' full jog speed.
  QSlider* speedSlider() const { return speed_; }
  /// Why the last jog or step was refused or ended, empty when nothing to say.
  QString reason() const;
  /// The line that says it, taken out of the panel: for a dock that keeps it in view under
  /// the scrolled panel (addDock's footer).
  QWidget* takeReasonLine();

 protected:
  void hideEvent(QHideEvent* event) override;
  /// While a jog runs: any mouse release, any key release but the held key's auto-repeat.
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool stillHeld() const;
  void refresh();
  void showReason(const QString& text, link::RejectReason reason);
  /// A held jog stopped because the pointer left its button, still pressed.
  void showPointerLeft();
  void onStatus();
  double speed(int axis) const;
  void step(int axis, int direction);

  RtConnection& rt_;
  QSlider* speed_;
  class ValueField* step_size_;
  class MessageLine* reason_;
  QLabel* speed_value_;
  QTimer* refresh_;
  QPushButton* buttons_[7][2] = {};
  int axis_ = -1, direction_ = 0;
  Hold hold_ = Hold::kKey;
  int reason_state_ = -1;         ///< the state a shown refusal was for (cleared on leaving it), -1
  bool jog_started_ = false;      // the press went out: what follows are refreshes
  std::uint64_t jog_serial_ = 0;  ///< the jog running: a reply to an earlier one is ignored
  JogAxes axes_;
};

}  // namespace nacelle::ui
