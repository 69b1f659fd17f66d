// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's dynamic parameters as an excitation run can see them, in the order of the
// regressor's columns (five_bar_regressor.hpp): paper eq. 28's essential parameters and a
// viscous friction per motor,
//   zz_1R, zz_2R  (motor-side inertias: rotor, proximal link and the elbow's share of a distal
//                  link, kg·m²),
//   fs_1, fs_2    (Coulomb friction, N·m),
//   fv_1, fv_2    (viscous friction, N·m·s/rad; 0 in the paper's model, not essential there),
//   m_R           (the platform's point mass with the distal links' C-side share, kg),
// 7 parameters, all base for a run that moves both motors at varied speeds and accelerates the
// platform. Not identifiable: the distal links' masses apart from those lumps (only their
// shares at B, D and C move anything in this model), their own rotational inertia about
// their centres (the model neglects it; it is a second-order term that would need its own
// column), and gravity (the robot works in a horizontal plane). A common torque gain error
// scales every column alike and is indistinguishable from scaling all parameters.

#include <string>

#include <Eigen/Core>

#include "control/five_bar_controller.hpp"

namespace nacelle::identification {

inline constexpr int kFiveBarParameterCount = 7;
using FiveBarParameterVector = Eigen::Matrix<double, kFiveBarParameterCount, 1>;

/// Column indices of the parameters in FiveBarParameterVector and the regressor.
inline constexpr int kMotorInertia = 0;  ///< + motor index 0, 1
inline constexpr int kMotorCoulomb = 2;  ///< + motor index
inline constexpr int kMotorViscous = 4;  ///< + motor index
inline constexpr int kPlatformMass = 6;

/// A controller model's parameters (a robot config's model: section).
inline FiveBarParameterVector fiveBarParameters(const control::FiveBarControlSettings& s) {
  FiveBarParameterVector v;
  v << s.motor_inertia[0], s.motor_inertia[1], s.coulomb[0], s.coulomb[1], s.viscous[0],
      s.viscous[1], s.platform_mass;
  return v;
}

/// "motor_inertia[1]", "platform_mass": for messages and reports.
std::string fiveBarParameterName(int index);

}  // namespace nacelle::identification
