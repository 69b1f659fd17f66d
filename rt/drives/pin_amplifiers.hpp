// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// N amplifiers seen through pins: a command out, position (and optionally velocity) feedback
// in, an enable out, ready and fault in, each pin a `volatile` word that another component (a
// board's driver, a simulated robot) reads or writes between our cycles — LinuxCNC HAL's pins,
// whose types (hal_float_t*, hal_bit_t*) are exactly these. Calibration turns the board's units
// into Nacelle's. RT thread: nothing here allocates, locks or makes a system call.

#include <array>
#include <cmath>
#include <cstdint>

namespace nacelle::drives {

/// Where a pin's value is: HAL moves a pin onto its signal's storage when `net` links it (in
/// another process, at any time), so a component keeps the address of the pin's pointer and
/// follows it every cycle, never a copy of it.
template <class T>
using Pin = T* const volatile*;

/// One amplifier's pins; `velocity` may be null (then velocity comes from the position).
struct AmplifierPins {
  Pin<volatile double> command = nullptr;    ///< out: force (N) or torque (N·m) in board units
  Pin<volatile double> position = nullptr;   ///< in: board units
  Pin<volatile double> velocity = nullptr;   ///< in: board units per s
  Pin<volatile bool> enable = nullptr;       ///< out
  Pin<volatile bool> ready = nullptr;        ///< in
  Pin<volatile bool> fault = nullptr;        ///< in
  Pin<volatile bool> fault_reset = nullptr;  ///< out, optional: pulsed by a Reset
  /// in, optional: the travel's end switches, wired normally closed (TRUE: not reached).
  Pin<volatile bool> limit_min = nullptr;
  Pin<volatile bool> limit_max = nullptr;
  Pin<volatile bool> home = nullptr;  ///< in, optional: the home switch (TRUE: on it)
  /// io, optional: the encoder's index-enable (hostmot2's encoder.NN.index-enable). Set TRUE to
  /// arm; the driver zeroes the count at the next index pulse and sets it back to FALSE.
  Pin<volatile bool> index_enable = nullptr;
};

/// How a board's units meet Nacelle's, per drive.
struct AmplifierCalibration {
  double position_scale = 1.0;   ///< Nacelle unit (m, rad) per board unit, its sign the direction
  double position_offset = 0.0;  ///< Nacelle unit at board 0 (absolute encoders' stored offset)
  double command_scale = 1.0;    ///< board unit (V, A, ...) per N or N·m, its sign the direction
  /// 0: velocity from the velocity pin; > 0: the position differentiated, filtered with this
  /// time constant (s).
  double velocity_filter = 0.0;
};

template <int N>
class PinAmplifiers {
 public:
  PinAmplifiers(const std::array<AmplifierPins, N>& pins,
                const std::array<AmplifierCalibration, N>& calibration, double period)
      : pins_(pins),
        calibration_(calibration),
        requested_(calibration),
        start_(calibration),
        period_(period) {}

  /// Bit i: amplifier i + 1's position calibration in use is no longer the one it started
  /// with (a setp since): what to suspect when the positions stop agreeing.
  std::uint32_t recalibrated() const noexcept {
    std::uint32_t mask = 0;
    for (std::size_t i = 0; i < N; ++i)
      if (calibration_[i].position_scale != start_[i].position_scale ||
          calibration_[i].position_offset != start_[i].position_offset)
        mask |= 1u << i;
    return mask;
  }

  /// A new calibration for amplifier `i` (HAL parameters a lab sets with setp). It takes
  /// effect only while the drives are off, so no position or force jumps under a moving robot;
  /// one that is not finite, or scales by 0, is refused (false; the previous one stays): a
  /// command scale of 0 would send 0 N while the machine believes it pushes.
  bool requestCalibration(int i, double position_scale, double position_offset,
                          double command_scale) noexcept {
    if (!std::isfinite(position_scale) || position_scale == 0.0 ||
        !std::isfinite(position_offset) || !std::isfinite(command_scale) || command_scale == 0.0)
      return false;
    AmplifierCalibration& r = requested_[static_cast<std::size_t>(i)];
    r.position_scale = position_scale;
    r.position_offset = position_offset;
    r.command_scale = command_scale;
    return true;
  }

  /// Home switches pressed at the last read (bit i: amplifier i + 1).
  std::uint32_t homeSwitches() const noexcept { return home_switch_; }

  /// Arms amplifier `i`'s encoder index; false if it has no index-enable pin.
  bool armIndex(int i) noexcept {
    const AmplifierPins& p = pins_[static_cast<std::size_t>(i)];
    if (p.index_enable == nullptr) return false;
    **p.index_enable = true;
    index_armed_ |= 1u << i;
    return true;
  }
  /// Encoders whose armed index came before the last read (bit i: amplifier i + 1).
  std::uint32_t indexFired() const noexcept { return index_fired_; }
  /// What amplifier `i`'s index reads in Nacelle's units: the driver's count is 0 there, so
  /// the calibration's offset.
  double indexPosition(int i) const noexcept {
    return calibration_[static_cast<std::size_t>(i)].position_offset;
  }

  /// The calibration amplifier `i` will use once the drives are off (the one in use if none
  /// is waiting).
  const AmplifierCalibration& requestedCalibration(int i) const {
    return requested_[static_cast<std::size_t>(i)];
  }

  /// The calibration in use for amplifier `i`.
  const AmplifierCalibration& calibration(int i) const {
    return calibration_[static_cast<std::size_t>(i)];
  }

  /// Feedback in Nacelle's units; bit i of `ready` / `faulted`: amplifier i + 1.
  void read(double* position, double* velocity, std::uint32_t& ready, std::uint32_t& faulted,
            std::uint32_t& limit_min_open, std::uint32_t& limit_max_open) noexcept {
    if (!enabled_) applyRequestedCalibration();
    ready = 0;
    faulted = 0;
    limit_min_open = 0;
    limit_max_open = 0;
    home_switch_ = 0;
    index_fired_ = 0;
    for (int i = 0; i < N; ++i) {
      const AmplifierPins& p = pins_[static_cast<std::size_t>(i)];
      const AmplifierCalibration& c = calibration_[static_cast<std::size_t>(i)];
      const double raw = **p.position;  // volatile: read once
      position[i] = c.position_scale * raw + c.position_offset;
      // The driver clears an armed index-enable when the index comes: the count restarted, so
      // this read's jump is no motion.
      const bool index = (index_armed_ & (1u << i)) != 0 && !**p.index_enable;
      if (index) {
        index_armed_ &= ~(1u << i);
        index_fired_ |= 1u << i;
      }
      if (c.velocity_filter > 0.0 || p.velocity == nullptr) {
        double& v = filtered_[static_cast<std::size_t>(i)];
        if (started_ && !index) {
          const double derivative =
              (position[i] - previous_[static_cast<std::size_t>(i)]) / period_;
          const double a = period_ / (period_ + c.velocity_filter);
          v += a * (derivative - v);
        }
        velocity[i] = v;
      } else {
        velocity[i] = c.position_scale * **p.velocity;
      }
      previous_[static_cast<std::size_t>(i)] = position[i];
      if (**p.ready) ready |= 1u << i;
      if (**p.fault) faulted |= 1u << i;
      if (p.limit_min != nullptr && !**p.limit_min) limit_min_open |= 1u << i;
      if (p.limit_max != nullptr && !**p.limit_max) limit_max_open |= 1u << i;
      if (p.home != nullptr && **p.home) home_switch_ |= 1u << i;
    }
    started_ = true;
  }

  /// A pulse of kFaultResetSeconds on every fault-reset output, over the next writes; false if
  /// the pins have none.
  bool pulseFaultReset() noexcept {
    for (const AmplifierPins& p : pins_)
      if (p.fault_reset == nullptr) return false;
    reset_writes_left_ = static_cast<int>(std::ceil(kFaultResetSeconds / period_));
    return true;
  }
  static constexpr double kFaultResetSeconds = 0.02;
  /// Until the write that takes the outputs back to FALSE: a reset is over only then.
  bool faultResetPulsing() const noexcept { return reset_writes_left_ > 0 || reset_high_; }

  /// Commands in N (N·m) and the enables; with `enabled` false the commands are 0.
  void write(const double* command, bool enabled) noexcept {
    enabled_ = enabled;
    const bool resetting = reset_writes_left_ > 0;
    if (resetting) --reset_writes_left_;
    reset_high_ = resetting;
    for (int i = 0; i < N; ++i) {
      const AmplifierPins& p = pins_[static_cast<std::size_t>(i)];
      if (p.fault_reset != nullptr) **p.fault_reset = resetting;
      **p.command =
          enabled ? calibration_[static_cast<std::size_t>(i)].command_scale * command[i] : 0.0;
      **p.enable = enabled;
    }
  }

 private:
  std::array<AmplifierPins, N> pins_;
  void applyRequestedCalibration() noexcept {
    bool changed = false;
    for (std::size_t i = 0; i < N; ++i) {
      AmplifierCalibration& c = calibration_[i];
      const AmplifierCalibration& r = requested_[i];
      if (c.position_scale == r.position_scale && c.position_offset == r.position_offset &&
          c.command_scale == r.command_scale)
        continue;
      c.position_scale = r.position_scale;
      c.position_offset = r.position_offset;
      c.command_scale = r.command_scale;
      changed = true;
    }
    if (changed) started_ = false;  // the velocity filter starts again in the new units
  }

  std::array<AmplifierCalibration, N> calibration_, requested_, start_;
  bool enabled_ = false;
  int reset_writes_left_ = 0;
  bool reset_high_ = false;
  std::uint32_t home_switch_ = 0;
  std::uint32_t index_armed_ = 0, index_fired_ = 0;
  double period_;
  std::array<double, N> previous_{}, filtered_{};
  bool started_ = false;
};

}  // namespace nacelle::drives
