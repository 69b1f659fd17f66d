// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/five_bar_parameters.hpp"

namespace nacelle::identification {

std::string fiveBarParameterName(int index) {
  const auto motor = [&](const char* name, int first) {
    return std::string(name) + "[" + std::to_string(index - first) + "]";
  };
  if (index < kMotorCoulomb) return motor("motor_inertia", kMotorInertia);
  if (index < kMotorViscous) return motor("coulomb", kMotorCoulomb);
  if (index < kPlatformMass) return motor("viscous", kMotorViscous);
  return "platform_mass";
}

}  // namespace nacelle::identification
