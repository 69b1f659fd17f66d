// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Every file Nacelle reads (robot configs, programs) is read here: only a regular file, only
// up to a sane size, opened without blocking, so that /dev/zero, a FIFO or a huge file is
// refused with a message instead of hanging a program or filling its memory.

#include <cstddef>
#include <filesystem>
#include <string>

namespace nacelle::config {

inline constexpr std::size_t kMaxTextFile = 1 << 20;  ///< 1 MiB: far beyond any config or program

/// The file's text; throws ConfigError naming the file and what is wrong with it.
std::string readTextFile(const std::filesystem::path& file, const char* what);

}  // namespace nacelle::config
