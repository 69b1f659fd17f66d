// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An excitation through a machine's link, for whichever client runs it (nacelle-ctl, the
// console): the commands that send and start it, and its run as the telemetry shows it (every
// cycle with excitation_period set) in the identification's terms (time from the cycles, the
// encoders' readings, the commands sent) and as CSV, kept as it came before anything refuses it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "identification/archi_identification.hpp"
#include "identification/five_bar_identification.hpp"
#include "link/channel_list.hpp"
#include "link/link_layout.hpp"
#include "trajectory/excitation.hpp"

namespace nacelle::identify {

/// One cycle of an excitation as the identification takes it: the encoders' readings and what
/// the drives were sent (ARCHI's 4 forces, N; DexTAR's 2 torques, N·m).
struct ExcitationSample {
  std::uint64_t cycle = 0;
  double time = 0.0;                    ///< s since nacelle-rt started
  std::uint32_t excitation_period = 0;  ///< k + 1 in period k (TelemetrySample's)
  std::int32_t assembly_mode = 0;       ///< DexTAR's, 0 for ARCHI
  double q[4] = {}, applied[4] = {};
};

/// Reads ExcitationSamples out of telemetry by channel name: "q1".."qN" and the drives'
/// commands, ARCHI's "F1".."F4" or DexTAR's "torque1", "torque2" (and "assembly_mode").
class ExcitationChannels {
 public:
  static ExcitationChannels archi(const std::vector<link::ChannelInfo>& table);
  static ExcitationChannels fiveBar(const std::vector<link::ChannelInfo>& table);

  /// The channels this robot's table lacks ("q3, F3"): empty when every one is there.
  const std::string& missing() const noexcept { return missing_; }
  ExcitationSample read(const link::TelemetrySample& s) const noexcept;

 private:
  ExcitationChannels(const std::vector<link::ChannelInfo>& table, int drives, const char* applied,
                     const char* mode);
  int drives_ = 0;
  int q_[4] = {-1, -1, -1, -1}, applied_[4] = {-1, -1, -1, -1}, mode_ = -1;
  std::string missing_;
};

/// The duration (s) of a slow quintic from `from` to `to` (x, y, θ) at a mean `speed` (m/s of
/// the centre, and 10 rad/s of turn per m/s): a quintic peaks at 1.875 times its mean speed.
double approachDuration(const double* from, const double* to, double speed);

/// A kExcitationSeries command per coordinate (a row of `a`, `b`), then the kExcite that runs
/// them from `start` (x, y, θ; DexTAR θ 0).
std::vector<link::Command> excitationCommands(const trajectory::FourierCoefficients& a,
                                              const trajectory::FourierCoefficients& b,
                                              const double (&start)[3], double period, int periods);

/// Empty if the cycles follow each other without a gap; else what is wrong ("a gap after
/// cycle 1234"). `what`: "the excitation".
std::string recordingGap(const std::vector<ExcitationSample>& samples, const std::string& what);

/// `period`: the machine's control period (s).
identification::ArchiRecording archiRecording(const std::vector<ExcitationSample>& samples,
                                              double period);
identification::FiveBarRecording fiveBarRecording(const std::vector<ExcitationSample>& samples,
                                                  double period);

/// time_s, q1..qN, applied1..appliedN, cycle, excitation_period, assembly_mode; `drives` 4
/// (ARCHI) or 2. False if the file cannot be written.
bool saveRecordingCsv(const std::filesystem::path& file,
                      const std::vector<ExcitationSample>& samples, int drives);

/// A recording saveRecordingCsv wrote, back as samples (time, q, applied, cycle,
/// excitation_period, assembly_mode); empty with the reason in `why` (file and line) when it
/// cannot be read, has another robot's columns, or a value that is not a finite number.
std::vector<ExcitationSample> readRecordingCsv(const std::filesystem::path& file, int drives,
                                               std::string& why);

}  // namespace nacelle::identify
