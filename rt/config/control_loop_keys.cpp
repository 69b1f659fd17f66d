// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/control_loop_keys.hpp"

#include "control/control_rate.hpp"

namespace nacelle::config {

ControlLoopKeys readControlLoopKeys(const ConfigDocument& doc, double min_frequency,
                                    double max_frequency) {
  ControlLoopKeys keys;
  // As nacelle-rt's --rate (control/control_rate.hpp).
  keys.rate = doc.number("control.rate", "Hz", control::kMinControlRate, control::kMaxControlRate);
  keys.natural_frequency =
      doc.number("control.natural_frequency", "Hz", min_frequency, max_frequency);
  if (control::controlRateProblem(keys.rate, keys.natural_frequency) !=
      control::ControlRateProblem::kNone)
    doc.fail("control.natural_frequency", "must be below a tenth of control.rate");
  keys.damping_ratio = doc.number("control.damping_ratio", "1", 0.5, 2.0);
  return keys;
}

}  // namespace nacelle::config
