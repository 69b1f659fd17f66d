// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Keyboard jogging for the whole console: Ctrl + arrows jog x and y, Ctrl + Page Up/Down θ,
// those of them the robot has, while the key is held; its release (or the jog panel's own rules:
// focus lost, panel hidden) ends the jog. Seen application-wide, before whichever widget has the
// keyboard. GUI thread.

#include <QObject>

namespace nacelle::ui {

class JogPanel;

class KeyJog : public QObject {
 public:
  /// Watches every key of the application.
  KeyJog(JogPanel* jog, QObject* parent);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  JogPanel* jog_;
  int key_ = 0;  ///< the key that runs the jog, 0 none
};

}  // namespace nacelle::ui
