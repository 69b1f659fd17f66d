// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI's dynamic parameters as an excitation run can see them, in the order of the
// regressor's columns (ArchiRegressor).
//
// The model lumps each arm half at its carriage and half at its joint point, so a run sees
//   m_t = m_n + 2 m_a        (the nacelle's translating mass, kg),
//   I_t = I_n + 2 m_a d²     (its rotating inertia about C, kg·m²),
//   m_q,i = m_c,i + m_a/2    (drive i's moving mass, kg),
//   f_v,i, f_c,i             (drive i's viscous, N·s/m, and Coulomb, N, friction),
// 14 parameters. m_n, m_a, I_n and m_c,i apart are not identifiable (only these sums move
// anything); writing a config back takes m_a from the nominal model. A drive's force gain g_i
// (force out per force commanded) is not identified: a common gain g scales every equation
// alike, so it is indistinguishable from scaling all masses and frictions by 1/g (and the
// identified values are then those in commanded newtons, which is what a controller needs);
// unequal gains let part of the internal force, which the J_mᵀ projection otherwise removes,
// leak into the equations as a model error.

#include <array>
#include <string>

#include <Eigen/Core>

#include "robots/archi/archi_model.hpp"
#include "robots/archi/archi_types.hpp"

namespace nacelle::identification {

inline constexpr int kArchiParameterCount = 14;
using ArchiParameterVector = Eigen::Matrix<double, kArchiParameterCount, 1>;

/// Column indices of the parameters in ArchiParameterVector and the regressor.
inline constexpr int kTranslatingMass = 0;
inline constexpr int kRotatingInertia = 1;
inline constexpr int kDriveMass = 2;         ///< + drive index 0–3
inline constexpr int kViscousFriction = 6;   ///< + drive index
inline constexpr int kCoulombFriction = 10;  ///< + drive index

struct ArchiDynamicParameters {
  double translating_mass = 0.0;                                     ///< m_n + 2 m_a (kg)
  double rotating_inertia = 0.0;                                     ///< I_n + 2 m_a d² (kg·m²)
  archi::DriveVector drive_mass = archi::DriveVector::Zero();        ///< m_c,i + m_a/2 (kg)
  archi::DriveVector viscous_friction = archi::DriveVector::Zero();  ///< N·s/m
  archi::DriveVector coulomb_friction = archi::DriveVector::Zero();  ///< N

  ArchiParameterVector vector() const {
    ArchiParameterVector v;
    v << translating_mass, rotating_inertia, drive_mass, viscous_friction, coulomb_friction;
    return v;
  }
  static ArchiDynamicParameters fromVector(const ArchiParameterVector& v) {
    return {v[kTranslatingMass], v[kRotatingInertia], v.segment<4>(kDriveMass),
            v.segment<4>(kViscousFriction), v.segment<4>(kCoulombFriction)};
  }
};

/// The parameters of a model whose drives are all alike (a robot config's).
inline ArchiDynamicParameters lumpedParameters(const archi::ArchiModel& m) {
  const double d = m.nacelle_half_width;
  const archi::DriveVector all = archi::DriveVector::Ones();
  return {m.nacelle_mass + 2.0 * m.arm_mass, m.nacelle_inertia + 2.0 * m.arm_mass * d * d,
          (m.carriage_mass + 0.5 * m.arm_mass) * all, m.viscous_friction * all,
          m.coulomb_friction * all};
}

/// "drive_mass[2]", "rotating_inertia": for messages and reports.
std::string parameterName(int index);
/// The unit of parameter `index` ("kg", "kg*m^2", "N*s/m", "N").
std::string parameterUnit(int index);

}  // namespace nacelle::identification
