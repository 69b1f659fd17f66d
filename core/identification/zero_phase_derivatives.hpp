// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Velocities and accelerations of recorded positions, offline: a low-pass Butterworth filter
// run forward and then backward (zero phase: the derivatives are not late against the forces,
// which a causal filter's lag would make them) and central differences (exact to second order
// for the band the filter leaves). Offline, so the whole run is there to filter backwards, and
// a filter flat over the excitation's few hertz leaves its motion as it was.

#include <Eigen/Core>

namespace nacelle::identification {

/// Each column of `samples` (one row per sample at `rate` Hz) low-passed at `cutoff` Hz by a
/// second-order Butterworth forward and backward (fourth order in magnitude, no phase). Each
/// pass starts at rest at its first sample, which suits runs that start and end at rest.
Eigen::MatrixXd zeroPhaseLowPass(const Eigen::MatrixXd& samples, double cutoff, double rate);

/// First and second derivatives of each column by central differences over `period` s; the
/// first and last rows take their neighbour's (a run's ends are at rest and are left out of a
/// fit).
void centralDifferences(const Eigen::MatrixXd& samples, double period, Eigen::MatrixXd& first,
                        Eigen::MatrixXd& second);

}  // namespace nacelle::identification
