// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What an excitation design gives, either robot's: the excitation, how well it conditions the
// regressor, and whether it keeps within every limit.

#include <string>

namespace nacelle::identification {

template <class Excitation>
struct ExcitationDesign {
  Excitation excitation;
  double condition_number = 0.0;  ///< of the column-scaled regressor over one period
  bool feasible = false;          ///< within every limit at every check sample
  std::string problem;            ///< what the best design still breaks when not feasible
};

}  // namespace nacelle::identification
