// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What both robots' excitation designs do alike: the free Fourier coefficients into an
// excitation, the tally of its worst limit, a local search from one starting point (NLopt's
// COBYLA: derivative-free, the limits as one inequality constraint), and the best of several
// seeded starts.

#include <cmath>
#include <cstddef>
#include <exception>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "identification/fourier_series.hpp"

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

/// The free coefficients (per coordinate a_1..a_{H−1}, b_1..b_{H−1}) into an excitation of the
/// options' start, period and periods whose last harmonic keeps it at rest at t = 0.
template <class Excitation, class Options>
Excitation restingExcitation(const std::vector<double>& free, const Options& o) {
  Excitation e;
  e.start = o.start;
  e.period = o.period;
  e.periods = o.periods;
  restingCoefficients(free, o.harmonics, e.a, e.b);
  return e;
}

/// The largest share of a limit an excitation uses, minus one (≤ 0 within every limit), and
/// the first problem that made it so. The message is written only when asked for and past a
/// limit: the optimiser calls a check thousands of times.
class LimitTally {
 public:
  explicit LimitTally(std::string* problem) : problem_(problem) {}
  /// `usage` of a limit (1 at it); `what()` says what it is.
  template <class What>
  void note(double usage, const What& what) {
    if (usage - 1.0 > worst_) {
      worst_ = usage - 1.0;
      if (problem_ && worst_ > 0.0) *problem_ = what();
    }
  }
  double worst() const { return worst_; }

 private:
  std::string* problem_;
  double worst_ = -1.0;
};

/// The best design of `starts` searches, each from `free_count` coefficients drawn uniformly in
/// ±`spread` (the same seed gives the same design): `search` is given each start, and `judge`
/// turns the point it reaches into a design, ranked by excitationRank.
template <class Design, class Judge>
Design bestOfStarts(int free_count, int starts, double spread, unsigned seed,
                    const ExcitationSearch& search, Judge judge) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> draw(-spread, spread);
  Design best;
  double best_rank = std::numeric_limits<double>::infinity();
  for (int start = 0; start < starts; ++start) {
    std::vector<double> x(static_cast<std::size_t>(free_count));
    for (double& v : x) v = draw(rng);
    Design d = judge(searchFrom(std::move(x), search));
    const double rank = excitationRank(d.feasible, d.condition_number);
    if (rank < best_rank) {
      best_rank = rank;
      best = std::move(d);
    }
  }
  return best;
}

}  // namespace nacelle::identification
