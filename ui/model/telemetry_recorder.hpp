// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Records the full-rate telemetry to CSV while the plots run: a thread of its own with its own
// ring reader, so a busy GUI cannot make it lose samples (the ring holds 4 s). The cycle
// column proves it: consecutive numbers, or a counted gap.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "link/link_client.hpp"

namespace nacelle::ui {

struct RecordingSummary {
  std::uint64_t samples = 0;
  std::uint64_t missed = 0;  ///< samples lost (0 unless the recorder fell 4 s behind)
  std::uint64_t first_cycle = 0, last_cycle = 0;
  bool write_error = false;
};

class TelemetryRecorder {
 public:
  TelemetryRecorder() = default;
  ~TelemetryRecorder();
  TelemetryRecorder(const TelemetryRecorder&) = delete;
  TelemetryRecorder& operator=(const TelemetryRecorder&) = delete;

  /// Starts recording every sample from now into `file`; throws std::runtime_error if the file
  /// cannot be created. `client` must outlive the recording.
  void start(const std::filesystem::path& file, const link::LinkClient& client);
  /// Stops after writing what has arrived, closes the file, and says what was written.
  RecordingSummary stop();

  bool recording() const { return thread_.joinable(); }
  std::uint64_t samples() const { return samples_.load(std::memory_order_relaxed); }
  const std::filesystem::path& file() const { return file_; }

  /// The CSV header row: the sample's cycle, time, state, motion and timing, then each of the
  /// machine's channels as name[unit] (a pure number without brackets).
  static std::string header(const std::vector<link::ChannelInfo>& channels);
  /// One sample as a CSV row (no newline): its first `channels` channels.
  static std::string row(const link::TelemetrySample& sample, std::size_t channels);

 private:
  void run(link::TelemetryReader reader);

  std::filesystem::path file_;
  std::FILE* out_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> samples_{0};
  std::size_t channel_count_ = 0;  ///< of the recording's header
  RecordingSummary summary_;
};

}  // namespace nacelle::ui
