// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Keyboard jogging for the whole console: Ctrl + arrows jog x and y, Ctrl + Page Up/Down θ
// (ARCHI), while the key is held; its release (or the jog panel's own rules: focus lost, panel
// hidden) ends the jog. Seen application-wide, before whichever widget has the keyboard.
// GUI thread.

#include <QObject>

namespace nacelle::ui {

class JogPanel;

class KeyJog : public QObject {
 public:
  /// Watches every key of the application; `has_theta`: Page Up/Down jog θ.
  KeyJog(JogPanel* jog, bool has_theta, QObject* parent);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  JogPanel* jog_;
  bool has_theta_;
  int key_ = 0;  ///< the key that runs the jog, 0 none
};

}  // namespace nacelle::ui
