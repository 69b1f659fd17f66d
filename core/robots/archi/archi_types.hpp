// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Fixed-size Eigen types of the ARCHI problem; fixed sizes never touch the heap.

#include <Eigen/Core>

#include "robots/planar_pose.hpp"

namespace nacelle::archi {

using Pose = planar::Pose;            ///< the nacelle's (x m, y m, θ rad) in the base frame
using DriveVector = Eigen::Vector4d;  ///< one value per drive (positions m, forces N, ...)
using Wrench = Eigen::Vector3d;       ///< (Fx N, Fy N, Mz N·m) on the nacelle at C
using DriveJacobian = Eigen::Matrix<double, 4, 3>;  ///< J_m: q̇ = J_m ẋ

}  // namespace nacelle::archi
