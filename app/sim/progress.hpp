// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A long command's sign of life on stderr: cells done, rate and time left. On a terminal one
// line rewritten at most 5 times a second; otherwise (a log, CI, or asked to be quiet) one
// line per 10 %.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace nacelle::sim {

class Progress {
 public:
  /// `already`: cells done before this run (a resumed study), left out of the rate.
  Progress(std::string what, std::size_t total, std::size_t already = 0, bool quiet = false)
      : what_(std::move(what)),
        total_(total),
        done_(already),
        already_(already),
        last_tenth_(total == 0 ? 10 : 10 * already / total),
        terminal_(!quiet && ::isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()),
        shown_(start_) {}

  /// Ends a terminal's line left open by a run stopped before its last cell.
  void stop() {
    if (terminal_ && done_ < total_) std::fputc('\n', stderr);
  }

  /// `cells` more cells done.
  void step(std::size_t cells = 1) {
    done_ += cells;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t tenth = total_ == 0 ? 10 : 10 * done_ / total_;
    if (terminal_) {
      if (done_ < total_ && now - shown_ < std::chrono::milliseconds(200)) return;
    } else if (tenth == last_tenth_) {
      return;
    }
    shown_ = now;
    last_tenth_ = tenth;
    const double rate = elapsed > 0 ? static_cast<double>(done_ - already_) / elapsed : 0.0;
    const double left = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::fprintf(stderr, "%s%s: %zu/%zu cells (%.0f %%), %.1f cells/s, %.0f s left%s",
                 terminal_ ? "\r" : "", what_.c_str(), done_, total_,
                 total_ ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0,
                 rate, left, terminal_ ? (done_ == total_ ? "\n" : "   ") : "\n");
    std::fflush(stderr);
  }

 private:
  std::string what_;
  std::size_t total_, done_, already_, last_tenth_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, shown_;
};

}  // namespace nacelle::sim
