#include "program/program.hpp"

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

}  // namespace nacelle::program
