// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The loop's timing, handed to either robot's machine every cycle for telemetry and status.

#include <cstdint>

#include "link/link_layout.hpp"

namespace nacelle::machine {

struct CycleTiming {
  double wake_latency_us = 0.0;  ///< of this cycle
  double compute_us = 0.0;       ///< of the previous cycle
  link::TimingFigures wake_latency, compute;
  std::uint64_t overruns = 0;
};

}  // namespace nacelle::machine
