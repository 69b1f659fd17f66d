// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Every strategy's peak and RMS drive force over a span of the telemetry: the last plot window,
// or the current (else the last) move. The live comparison table is drawn from it; the samples
// are kept here, reduced to what the table needs, so that a hidden table loses nothing.
// GUI thread.

#include <cstdint>
#include <deque>

#include <Eigen/Core>

#include "link/link_layout.hpp"
#include "telemetry/archi_channels.hpp"

namespace nacelle::ui {

class StrategyWindow {
 public:
  struct Figures {
    double peak[3] = {};          ///< max |F| over drives and the span, by strategy (N)
    double rms[3] = {};           ///< over drives and the span (N)
    double per_drive[3][4] = {};  ///< max |F| by strategy and drive (N)
  };

  /// How far back the plot window reaches (s).
  void setSpan(double seconds) { span_ = seconds; }
  /// Over the current move (true) or over the plot window (false); starts afresh.
  void setOverCurrentMove(bool over_move);
  bool overCurrentMove() const { return over_move_; }

  /// One telemetry sample, in order: the machine's state, its time (s) and ARCHI's record.
  void add(std::uint32_t state, double time, const telemetry::ArchiRecord& r);
  void clear();

  bool empty() const { return kept_.empty(); }
  std::uint32_t applied() const { return applied_; }  ///< the newest sample's strategy
  Figures figures() const;

 private:
  struct Kept {
    double time;
    Eigen::Vector4d forces[3];  ///< per strategy (N)
  };
  std::deque<Kept> kept_;
  double span_ = 5.0;
  bool over_move_ = false;
  std::uint32_t applied_ = 1;
  std::uint32_t previous_state_ = 0;
};

}  // namespace nacelle::ui
