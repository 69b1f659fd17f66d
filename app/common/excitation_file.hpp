// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An excitation on disk, so that an identification's steps can run apart (nacelle-sim identify
// excite | run | solve | validate): JSON, `format: nacelle-excitation`, `version: 1`, the
// robot, the start, the period, the periods and the coefficients a and b (a row per
// coordinate, a column per harmonic), with the condition number it was designed for. Every
// value is checked on reading; a bad one is refused naming the file and the key.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "trajectory/excitation.hpp"

namespace nacelle::identify {

/// A file that cannot be read as an excitation, with the reason.
struct BadExcitationFile : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Either robot's excitation as the file holds it: start (x, y, θ; DexTAR θ 0).
struct ExcitationFile {
  std::string robot;  ///< "archi" or "dextar"
  double start[3] = {};
  double period = 0.0;
  int periods = 0;
  trajectory::FourierCoefficients a, b;
  double condition_number = 0.0;
};

void writeExcitationFile(const std::filesystem::path& file, const ExcitationFile& e);
/// Throws BadExcitationFile; `robot` non-empty refuses the other robot's file.
ExcitationFile readExcitationFile(const std::filesystem::path& file, const std::string& robot);

trajectory::CartesianExcitation archiExcitation(const ExcitationFile& e);
trajectory::FiveBarExcitation fiveBarExcitation(const ExcitationFile& e);
ExcitationFile excitationFile(const trajectory::CartesianExcitation& e, double condition_number);
ExcitationFile excitationFile(const trajectory::FiveBarExcitation& e, double condition_number);

}  // namespace nacelle::identify
