// SPDX-License-Identifier: GPL-3.0-or-later
#include "distribution/two_arm_like.hpp"

namespace nacelle::distribution {

void TwoArmLike::distribute(const DriveStatics& statics, const Wrench& wrench,
                            DistributionResult& out) const {
  Eigen::Vector4d wrench_and_squeeze;
  wrench_and_squeeze << wrench, preload_;
  out.forces = statics.two_arm_map * wrench_and_squeeze;
  completeResult(statics, wrench, out);
}

}  // namespace nacelle::distribution
