// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How the console's shared panels and windows (machine, home, identify, direction check) speak
// of the robot they serve: its layout (ui/window/*_layout.cpp) fills these in, so that no shared
// panel asks which robot it is. The defaults are a robot module's: drives, a planar pose.

#include <QString>
#include <cstddef>

namespace nacelle::ui {

struct RobotTerms {
  QString robot;              ///< as --robot takes it ("archi")
  QString drives = "drives";  ///< its actuators ("drives", "motors")
  QString pose = "pose";      ///< where its end is: "pose", or "point" for one without a θ
  QString end = "robot";      ///< what the operator sees there ("nacelle")
  bool rotates = true;        ///< the pose has a θ
  std::size_t actuators = 4;

  /// The direction check, drives off: how a hand moves each actuator ("push", "carriage",
  /// "towards +x"), what must grow ("position"), shown in `hand_unit` ("mm": `hand_scale` 1e3
  /// from the telemetry's m; "deg") and marked past `hand_threshold` of it.
  QString hand_verb = "push", hand_part = "carriage", hand_way = "towards +x";
  QString hand_measure = "position";
  QString hand_unit = "mm";
  double hand_scale = 1e3;
  double hand_threshold = 5.0;

  /// The identification's defaults: periods of the excitation and of the validation run (their
  /// lengths as the design makes them), and the file the identified config is offered as.
  int excitation_periods = 4, validation_periods = 2;
  QString excitation_period = " × 5 s", validation_period = " × 3.7 s";
  QString identified_file = "identified.yaml";

  /// "5 mm", "3°": the hand threshold as a sentence says it.
  QString handThresholdText() const {
    return hand_unit == "deg" ? QString("%1°").arg(hand_threshold)
                              : QString("%1 %2").arg(hand_threshold).arg(hand_unit);
  }
};

}  // namespace nacelle::ui
