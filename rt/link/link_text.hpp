// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Writing a link text field (an event's, a reply's, a fault's): printf-formatted into its
// fixed size, and a text too long for it ends in "…" after a whole word (a whole character at
// least), never cut mid-word or mid-character as if that were all it said. RT-safe: no
// allocation, no lock, no system call.

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace nacelle::link {

/// `text` (`size` bytes, NUL-terminated at size − 1 by a truncating snprintf) made to end in
/// "…": at the last space of its last 24 bytes if there is one, else at a UTF-8 boundary.
inline void ellipsize(char* text, std::size_t size) noexcept {
  if (size < 8) return;
  std::size_t cut = size - 4;  // room for "…" (3 bytes) and the NUL
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xc0) == 0x80) --cut;
  for (std::size_t i = cut; i > 0 && i + 24 > cut; --i)
    if (text[i - 1] == ' ') {
      cut = i - 1;
      break;
    }
  std::memcpy(text + cut, "\xe2\x80\xa6", 3);
  text[cut + 3] = '\0';
}

/// vsnprintf into a text field of `size` bytes, ending in "…" when it does not fit.
inline void formatTextV(char* text, std::size_t size, const char* format, va_list args) noexcept {
  const int n = std::vsnprintf(text, size, format, args);
  if (n > 0 && static_cast<std::size_t>(n) >= size) ellipsize(text, size);
}

/// snprintf into a text field of `size` bytes, ending in "…" when it does not fit.
[[gnu::format(printf, 3, 4)]] inline void formatText(char* text, std::size_t size,
                                                     const char* format, ...) noexcept {
  va_list args;
  va_start(args, format);
  formatTextV(text, size, format, args);
  va_end(args);
}

}  // namespace nacelle::link
