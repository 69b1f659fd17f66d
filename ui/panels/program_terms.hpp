// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the program panel, its editor and its step table know of the robot whose programs they
// edit: its preview pane (each robot's panels/*_preview_pane) says it, so that no panel asks
// which robot it serves.

#include <QString>
#include <string>
#include <vector>

namespace nacelle::ui {

struct ProgramTerms {
  std::string robot;       ///< the program file's robot, as --robot takes it ("archi")
  bool rotates = true;     ///< a pose has a θ (ARCHI's nacelle); false: a point (x, y)
  bool strategies = true;  ///< a step may choose the force distribution
  bool crossings = false;  ///< a step may cross the singularity and back
  /// What a step's predicted and measured peak is of ("drive force", "motor torque"), its unit
  /// and the decimals it is shown with.
  QString peak_of = "drive force";
  QString peak_unit = "N";
  int peak_decimals = 0;
  /// The telemetry channels the measured peak is taken over: the drives' commands.
  std::vector<std::string> command_channels;
  /// The robot's view draws the program's path (its goals, in order).
  bool draws_path = true;
};

}  // namespace nacelle::ui
