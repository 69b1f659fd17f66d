// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What an identification writes (nacelle-sim identify, nacelle-ctl identify): DIR/identified.yaml,
// the robot config with the identified values (source: identified, with the date, the run, %σ
// and the nominal they replace), and DIR/report.json, the contract for scripts (issue 35).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "identification/archi_identification.hpp"
#include "identification/five_bar_identification.hpp"
#include "plant/archi_plant.hpp"
#include "plant/five_bar_plant.hpp"
#include "robots/archi/archi_model.hpp"

namespace nacelle::identify {

/// A file of the output that could not be written.
struct CannotWrite : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One robot config key's figures: one value, or one per drive.
struct IdentifiedKey {
  std::string key;   ///< "masses.carriage_mass"
  std::string unit;  ///< as the config writes it
  bool per_drive = false;
  std::vector<double> nominal, identified, sigma_percent;  ///< identified empty: not identified
  std::vector<bool> base;
};

/// ARCHI's identification in the config's keys: a carriage's mass is the drive's moving mass
/// less half an arm, the nacelle's mass and inertia the lumps less the arms' share, the arm
/// mass (in every lump, alone in none) is not identified and keeps its nominal value.
std::vector<IdentifiedKey> archiConfigKeys(const archi::ArchiModel& nominal,
                                           const identification::ArchiIdentification& id);

/// The keys whose identified value makes no physical sense (a mass, inertia or friction not
/// above zero), as "masses.carriage_mass[2] = -0.1 kg": never written into a config.
std::vector<std::string> unphysical(const std::vector<IdentifiedKey>& keys);

/// DexTAR's identification in the config's model: keys, one list per motor and the platform mass.
std::vector<IdentifiedKey> dextarConfigKeys(const identification::FiveBarIdentification& r);

/// DexTAR's unphysical values: masses and inertias above zero, frictions not below it (the
/// paper's motors have no viscous friction: an identified 0 is a finding, a negative one is
/// not physics).
std::vector<std::string> unphysicalDextar(const std::vector<IdentifiedKey>& keys);

/// `source_config` with each identified key's value replaced; each a drive's list written as the
/// drives' mean, which the controller's model holds (the list is in the report). Its
/// simulation.plant: is set to `plant`, the simulated robot the run identified: otherwise its
/// unset values would follow the new model times the mismatch, and the identified config would
/// drive another plant than the one it was measured on.
void writeIdentifiedConfig(const std::filesystem::path& source_config,
                           const std::filesystem::path& out, const std::vector<IdentifiedKey>& keys,
                           const plant::ArchiPlantTruth& plant, const std::string& date,
                           const std::string& run, const std::string& program);

/// DexTAR's: `source_config` with each identified key's value replaced, a motor's key by its
/// list (the controller's model holds one value per motor), and simulation.plant: set to `plant`.
void writeIdentifiedDextarConfig(const std::filesystem::path& source_config,
                                 const std::filesystem::path& out,
                                 const std::vector<IdentifiedKey>& keys,
                                 const plant::FiveBarPlantParameters& plant,
                                 const std::string& date, const std::string& run,
                                 const std::string& program);

/// `offsets`: the drive offsets found by self-calibration (m, zero mean), empty when none.
void writeReport(const std::filesystem::path& out, double condition_number,
                 const std::vector<IdentifiedKey>& keys, double validation_rms_error_percent,
                 const std::vector<double>& offsets = {});

}  // namespace nacelle::identify
