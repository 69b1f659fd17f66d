// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What both robots' excitation designs do alike: a local search of the excitation's free
// Fourier coefficients from one starting point (NLopt's COBYLA: derivative-free, the limits as
// one inequality constraint), and how a finished start is ranked against the others.

#include <cmath>
#include <exception>
#include <vector>

#include <nlopt.hpp>

namespace nacelle::identification {

using NloptFunction = double (*)(const std::vector<double>&, std::vector<double>&, void*);

struct ExcitationSearch {
  double bound = 0.5;  ///< on each coefficient, ±
  int evaluations = 400;
  NloptFunction objective = nullptr;   ///< the condition number to minimise
  NloptFunction constraint = nullptr;  ///< ≤ 0 within every limit
  void* data = nullptr;
  double initial_step = 0.0;  ///< COBYLA's first step; 0: NLopt's (half the bounds' span)
};

/// The point one search from `x` reaches.
inline std::vector<double> searchFrom(std::vector<double> x, const ExcitationSearch& s) {
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(-s.bound);
  opt.set_upper_bounds(s.bound);
  opt.set_min_objective(s.objective, s.data);
  opt.add_inequality_constraint(s.constraint, s.data, 1e-6);
  opt.set_maxeval(s.evaluations);
  opt.set_xtol_rel(1e-4);
  if (s.initial_step > 0.0) opt.set_initial_step(s.initial_step);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // A roundoff-limited or failed start keeps its last point, judged like any other.
  }
  return x;
}

/// A finished start's rank, lower better: feasible designs first, then the better conditioned.
inline double excitationRank(bool feasible, double condition_number) {
  return (feasible ? 0.0 : 1e6) + (std::isfinite(condition_number) ? condition_number : 1e5);
}

}  // namespace nacelle::identification
