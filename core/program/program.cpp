// SPDX-License-Identifier: GPL-3.0-or-later
#include "program/program.hpp"

#include <cstdio>

namespace nacelle::program {

const char* stepName(StepKind kind) {
  switch (kind) {
    case StepKind::kMove:
      return "move";
    case StepKind::kDwell:
      return "dwell";
    case StepKind::kStrategy:
      return "strategy";
    case StepKind::kCrossing:
      return "crossing";
  }
  return "?";
}

void ProgramVerdict::refuse(const Program& program, int step, int pass, double t,
                            const std::string& what) {
  ok = false;
  failed_step = step;
  failed_pass = pass;
  failed_time = t;
  char head[96];
  std::snprintf(head, sizeof head, "step %d (%s)%s at t = %.3f s: ", step,
                stepName(program.steps[static_cast<std::size_t>(step - 1)].kind),
                pass > 1 ? (" of pass " + std::to_string(pass)).c_str() : "", t);
  problem = head + what;
}

}  // namespace nacelle::program
