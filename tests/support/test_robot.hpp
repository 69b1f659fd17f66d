// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The shipped ARCHI model and random poses and wrenches inside its working space, for tests.

#include <random>

#include "robots/archi/archi_model.hpp"
#include "robots/archi/archi_types.hpp"

namespace nacelle::testing {

/// resources/robots/archi.yaml, loaded as the programs load it.
const archi::ArchiModel& archiModel();

/// Uniform random poses that pass ArchiWorkspace::check, θ over a full turn and beyond.
class RandomArchiPoses {
 public:
  explicit RandomArchiPoses(unsigned seed) : rng_(seed) {}
  archi::Pose next();
  /// A valid pose whose arms are within `margin` rad of a singularity margin.
  archi::Pose nextNearMargin(double margin);
  archi::Wrench nextWrench(double force_scale, double moment_scale);
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

}  // namespace nacelle::testing
