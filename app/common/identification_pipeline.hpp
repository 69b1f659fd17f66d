// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An identification from design to files, whoever runs the excitations: nacelle-sim on the
// simulated plant in virtual time, nacelle-ctl through a running machine (standalone
// nacelle-rt or HAL). Design the excitation and the validation run (checked before anything
// moves), record both through `record`, solve, refuse what makes no physical sense, validate,
// write DIR/identified.yaml and DIR/report.json and print the table.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/identification_output.hpp"
#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "identification/archi_excitation.hpp"
#include "identification/archi_identification.hpp"
#include "identification/five_bar_excitation.hpp"
#include "identification/five_bar_identification.hpp"

namespace nacelle::identify {

/// The run cannot identify (exit 3), with the reason.
struct CannotIdentify : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The designed excitation's condition number a run must reach (issue 35).
inline constexpr double kMaxConditionNumber = 100.0;

/// Runs an excitation and returns its recording (`what`: "excitation", "validation run"), or
/// throws CannotIdentify.
using ArchiRecorder = std::function<identification::ArchiRecording(
    const identification::ArchiExcitation& excitation, const char* what)>;
using FiveBarRecorder = std::function<identification::FiveBarRecording(
    const identification::FiveBarExcitation& excitation, const char* what)>;

struct IdentifyRun {
  std::string program;  ///< "nacelle-sim identify": the config's comment says who wrote it
  std::string command;  ///< the command line that reproduces the run, for each key's `run:`
  unsigned seed = 1;
  std::string date;  ///< YYYY-MM-DD
  int periods = 0;   ///< of the excitation, 0: the design's default
  int validation_periods = 0;
};

/// Today's date in UTC, YYYY-MM-DD: what an identified value's `date:` says.
std::string todayUtc();

/// The validation's design: another seed, another period, fewer starts.
identification::ArchiExcitationOptions archiValidationOptions();
identification::FiveBarExcitationOptions fiveBarValidationOptions();

/// The designs `run` asks for: the excitation's and the validation's, or CannotIdentify.
identification::ArchiExcitationDesign designArchi(const archi::ArchiModel& model,
                                                  const IdentifyRun& run, bool validation);
identification::FiveBarExcitationDesign designFiveBar(const config::DextarConfig& c,
                                                      const IdentifyRun& run, bool validation);

/// A solved identification: what the console shows and either program writes.
struct Solved {
  std::vector<IdentifiedKey> keys;
  double condition_number = 0.0;  ///< of the run's base regressor (column-scaled)
  int equations = 0;              ///< fitted
  int excluded = 0;               ///< DexTAR: samples left out in the singular zone
  /// RMS error of the validation run's predicted forces (torques), % of their RMS: with the
  /// identified and with the nominal parameters.
  double validation_error = 0.0, nominal_error = 0.0;
  /// The validation run's measured and predicted (identified) model-side forces, by channel
  /// (ARCHI J_mᵀF along x, y, θ; DexTAR motor 1, 2), equation by equation: the figure's.
  std::vector<std::vector<double>> measured, predicted;
  std::vector<std::string> channels;  ///< "x (N)", "motor 1 (N·m)"
  std::string table;                  ///< the parameters, a line each, as the programs print
};

/// The identification of `excitation`, validated on `validation`; CannotIdentify with the
/// reason when a recording is refused, the run cannot tell a parameter apart or a value makes
/// no physical sense.
Solved solveArchi(const config::ArchiConfig& c, const identification::ArchiRecording& excitation,
                  const identification::ArchiRecording& validation);
Solved solveFiveBar(const config::DextarConfig& c,
                    const identification::FiveBarRecording& excitation,
                    const identification::FiveBarRecording& validation);

/// The identified config into `config_out` (from `config_file`, the plant's truth kept) and the
/// report into `report_out`; `run` says what ran, for each key's `run:`. CannotIdentify when a
/// file cannot be written.
void writeArchiFiles(const Solved& solved, const config::ArchiConfig& c,
                     const std::filesystem::path& config_file,
                     const std::filesystem::path& config_out,
                     const std::filesystem::path& report_out, const IdentifyRun& run,
                     const std::string& run_text, const std::vector<double>& offsets = {});
void writeFiveBarFiles(const Solved& solved, const config::DextarConfig& c,
                       const std::filesystem::path& config_file,
                       const std::filesystem::path& config_out,
                       const std::filesystem::path& report_out, const IdentifyRun& run,
                       const std::string& run_text);
/// ", 4 periods of 5 s" after the run's command.
std::string runText(const IdentifyRun& run, int periods, double period);

/// ARCHI. `offsets` (m, zero mean), the self-calibration's that `record` took off the
/// readings, go into the report; empty when none.
void identifyArchiRobot(const config::ArchiConfig& c, const std::filesystem::path& config_file,
                        const std::filesystem::path& dir, const IdentifyRun& run,
                        const ArchiRecorder& record, const std::vector<double>& offsets = {});

/// DexTAR.
void identifyDextarRobot(const config::DextarConfig& c, const std::filesystem::path& config_file,
                         const std::filesystem::path& dir, const IdentifyRun& run,
                         const FiveBarRecorder& record);

}  // namespace nacelle::identify
