// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A pose in the plane: what every robot of Nacelle's moves in, and what its machine, its moves,
// jogs and stops work in. Fixed-size: it never touches the heap.

#include <Eigen/Core>

namespace nacelle::planar {

/// (x m, y m, θ rad) in the base frame: ARCHI's nacelle, DexTAR's end effector (θ = 0), a
/// linear axis's carriage (y = θ = 0).
using Pose = Eigen::Vector3d;

}  // namespace nacelle::planar
