// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The keys both robots' `control:` sections share: the loop's rate and the error dynamics'
// natural frequency and damping. Read once here so that the two robots check them alike and
// word their problems alike; each robot's file reads its own keys around them.

#include "config/config_value.hpp"

namespace nacelle::config {

struct ControlLoopKeys {
  double rate = 0.0;               ///< Hz
  double natural_frequency = 0.0;  ///< Hz, of the error dynamics
  double damping_ratio = 0.0;
};

/// control.rate (as nacelle-rt's --rate), control.natural_frequency in [min_frequency,
/// max_frequency] Hz and below a tenth of the rate (the robot's gain commands accept that
/// range: the machine starts with gains an operator can also set), control.damping_ratio.
ControlLoopKeys readControlLoopKeys(const ConfigDocument& doc, double min_frequency,
                                    double max_frequency);

}  // namespace nacelle::config
