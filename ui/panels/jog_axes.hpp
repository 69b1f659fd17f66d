// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot's jog axes as the jog panel shows them: their names, speeds and notes. Each robot's
// layout gives its own (ui/window/*_layout.cpp); the panel knows no robot.

#include "link/link_layout.hpp"

namespace nacelle::ui {

struct JogAxes {
  /// By jog axis (link's: Cartesian x, y, θ, then the drives or motors); "" where the robot has
  /// no such axis.
  const char* names[link::kJogAxisCount];
  /// An axis's tooltip, "" for none; %1 is its drive's number.
  const char* tips[link::kJogAxisCount];
  /// Each axis's speed at a full slider (m/s, rad/s), within nacelle-rt's jog limits.
  double max_speed[link::kJogAxisCount];
  const char* speed_tip;    ///< the slider's: what 100 % is
  int stepped_axes;         ///< the first axes take steps too (the Cartesian ones)
  const char* step_unit;    ///< the step size's
  const char* drives_note;  ///< said once above the drive jogs (axis 3 on); "" for none
};

}  // namespace nacelle::ui
