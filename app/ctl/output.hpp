// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How nacelle-ctl prints what nacelle-rt reports: its JSON as text, the status as JSON, and
// the machine state as an operator reads it.

#include <string>

#include <nlohmann/json.hpp>

#include "link/link_client.hpp"

namespace nacelle::ctl {

/// JSON as one line, and never an abort on a text that is not UTF-8 (a scribbling client can
/// leave any bytes in the segment's texts): such bytes are replaced.
inline std::string jsonText(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

/// The whole status block, as `status --json` and every command's final state print it.
nlohmann::json statusJson(const link::Status& s);

/// A sample's channels by name (JSON has no NaN: an unknown value is null); `settings_only`:
/// those of kind kSetting alone (the robot's settings: ARCHI's strategy, DexTAR's ε, α, η).
nlohmann::json channelsJson(const link::TelemetrySample& s,
                            const std::vector<link::ChannelInfo>& table,
                            bool settings_only = false);

/// The state as an operator reads it: "e-stop (pressed by pid 12)", "enabled, limit recovery".
std::string stateLine(const link::Status& s);

}  // namespace nacelle::ctl
