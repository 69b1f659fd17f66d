// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The direction check of a newly wired robot, drives off: the operator pushes each carriage
// towards +x (turns each motor counter-clockwise) by hand, and its measured position must grow;
// one that shrinks has its position scale's sign wrong. This holds each drive's position when
// the check started and what it did since, from the telemetry; no widget code (the Direction
// check window draws it). GUI thread.

#include <array>
#include <cstddef>

namespace nacelle::ui {

/// What a drive's change since the start says of its direction.
enum class DirectionMark {
  kNotYet,   ///< not moved past the threshold either way
  kGrows,    ///< moved past +threshold: right
  kShrinks,  ///< moved past −threshold: the position scale's sign is wrong
};

/// The mark after a change of `change` from the start (the drive's display unit), given the
/// mark so far: past ±`threshold` it is that side's; in between the last one stands, so a
/// carriage let go of, or pushed back a little, keeps what it showed.
DirectionMark nextDirectionMark(DirectionMark previous, double change, double threshold);

class DirectionCheck {
 public:
  /// `drives` actuators (at most 4), their telemetry positions times `scale` shown in `unit`
  /// (ARCHI's carriages 1e3, "mm", marked past 5; DexTAR's motors 180/π, "deg", past 3).
  DirectionCheck(std::size_t drives, double scale, const char* unit, double threshold);

  std::size_t drives() const { return drives_; }
  /// "mm" or "deg": the unit of position(), change() and threshold().
  const char* unit() const { return unit_; }
  /// How far a drive must move to be marked, in unit().
  double threshold() const { return threshold_; }

  /// Starts again from the next sample: every change back to 0, every mark cleared.
  void restart() { started_ = false; }
  /// The latest measured positions of drives()' drives (m, DexTAR rad); the first after a
  /// restart is the start.
  void update(const std::array<double, 4>& q);
  bool started() const { return started_; }

  /// Drive `i`'s measured position (unit()), its change since the start and its mark.
  double position(std::size_t i) const { return position_[i]; }
  double change(std::size_t i) const { return position_[i] - start_[i]; }
  DirectionMark mark(std::size_t i) const { return marks_[i]; }

 private:
  std::size_t drives_;
  double scale_;
  const char* unit_;
  double threshold_;
  bool started_ = false;
  std::array<double, 4> start_{}, position_{};
  std::array<DirectionMark, 4> marks_{};
};

}  // namespace nacelle::ui
