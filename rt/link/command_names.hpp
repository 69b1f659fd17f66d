// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The named parts of a Command: a robot's settings (by their channels' names), presets and
// experiments. A client writes them here; the RT reads them here without trusting them — a
// name field another process wrote may hold no terminating NUL, so every read is bounded by
// the field's size. RT-safe: no allocation, no lock, no system call.

#include <cstring>
#include <initializer_list>
#include <string_view>
#include <utility>

#include "link/link_layout.hpp"

namespace nacelle::link {

/// The text of a name field: up to its first NUL, or the whole field when it has none (a
/// client that wrote garbage; such a name then matches nothing a robot declares).
template <std::size_t N>
std::string_view nameOf(const char (&field)[N]) noexcept {
  const void* end = std::memchr(field, '\0', N);
  return {field, end ? static_cast<std::size_t>(static_cast<const char*>(end) - field) : N};
}

/// Writes `name` into `field`; false (the field left empty) when it does not fit with its NUL.
inline bool setName(char (&field)[kChannelNameSize], std::string_view name) noexcept {
  std::memset(field, 0, kChannelNameSize);
  if (name.size() >= kChannelNameSize) return false;
  std::memcpy(field, name.data(), name.size());
  return true;
}

/// kSetSettings of `values` (name, value), blended in over `blend` seconds where the robot
/// blends. At most kMaxCommandSettings values: the rest are left out (a client's bug, which
/// the count it sent shows).
inline Command settingsCommand(std::initializer_list<std::pair<std::string_view, double>> values,
                               double blend = 0.0) noexcept {
  Command c;
  c.type = CommandType::kSetSettings;
  c.duration = blend;
  for (const auto& [name, value] : values) {
    if (c.setting_count == kMaxCommandSettings) break;
    setName(c.settings[c.setting_count].name, name);
    c.settings[c.setting_count].value = value;
    ++c.setting_count;
  }
  return c;
}

/// kRunPreset of the preset `name`.
inline Command presetCommand(std::string_view name) noexcept {
  Command c;
  c.type = CommandType::kRunPreset;
  setName(c.name, name);
  return c;
}

/// kRunExperiment `experiment` on the preset move `preset` ("" for the command's pose,
/// duration and profile, which the caller then sets).
inline Command experimentCommand(std::string_view experiment, std::string_view preset) noexcept {
  Command c;
  c.type = CommandType::kRunExperiment;
  setName(c.name, experiment);
  setName(c.preset, preset);
  return c;
}

/// The value `c` gives the setting `name`, or nullptr.
inline const double* settingIn(const Command& c, std::string_view name) noexcept {
  const std::uint32_t count =
      c.setting_count < kMaxCommandSettings ? c.setting_count : kMaxCommandSettings;
  for (std::uint32_t i = 0; i < count; ++i)
    if (nameOf(c.settings[i].name) == name) return &c.settings[i].value;
  return nullptr;
}

}  // namespace nacelle::link
