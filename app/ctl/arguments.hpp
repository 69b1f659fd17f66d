// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Strict parsing of the arguments CLI11 leaves as text: comma-separated numbers, poses and
// profile names. Every failure is a Usage naming the argument.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "trajectory/motion_profile.hpp"

namespace nacelle::ctl {

/// Exactly `count` finite numbers separated by commas ("0.95,-0.5,1.5708").
std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what);

/// True if a --pose gives only X,Y (DexTAR's point).
bool isPlanarPose(const std::string& text);

/// --pose as X,Y,THETA; a planar X,Y gets THETA 0.
std::array<double, 3> parsePose(const std::string& text);

/// --profile: sine-ramp, cycloidal or quintic.
trajectory::ProfileKind parseProfileArgument(const std::string& name);

}  // namespace nacelle::ctl
