// SPDX-License-Identifier: GPL-3.0-or-later
#include "identification/archi_parameters.hpp"

namespace nacelle::identification {

std::string parameterName(int index) {
  const auto drive = [&](const char* name, int first) {
    return std::string(name) + "[" + std::to_string(index - first) + "]";
  };
  if (index == kTranslatingMass) return "translating_mass";
  if (index == kRotatingInertia) return "rotating_inertia";
  if (index < kViscousFriction) return drive("drive_mass", kDriveMass);
  if (index < kCoulombFriction) return drive("viscous_friction", kViscousFriction);
  return drive("coulomb_friction", kCoulombFriction);
}

std::string parameterUnit(int index) {
  if (index == kRotatingInertia) return "kg*m^2";
  if (index < kViscousFriction) return "kg";
  if (index < kCoulombFriction) return "N*s/m";
  return "N";
}

}  // namespace nacelle::identification
