// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// nacelle-ctl's JSON as text: one line, and never an abort on a text that is not UTF-8 (a
// scribbling client can leave any bytes in the segment's texts): such bytes are replaced.

#include <string>

#include <nlohmann/json.hpp>

namespace nacelle::ctl {

inline std::string jsonText(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace nacelle::ctl
