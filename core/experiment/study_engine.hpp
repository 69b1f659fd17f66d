// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The study engine: a StudySpec expanded into cells, each one experiment on nacelle-sim's
// experiment path, written as one fixed-precision CSV row. ARCHI: one cell one move under one
// strategy (the move check, then runArchiMove); its cells come in groups, one per move case
// (sweep point, goal, duration, profile, plant draw) holding every strategy of the case, so
// each row can give its peak against min-2's of the same case. DexTAR: one cell one
// singularity crossing (runCrossing), a group of one. The robot's model, controller and plant
// at each sweep point are given (app/sim reads them from the robot configuration).

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "control/archi_controller.hpp"
#include "control/five_bar_controller.hpp"
#include "experiment/study_spec.hpp"
#include "plant/archi_plant.hpp"
#include "plant/five_bar_plant.hpp"
#include "robots/archi/archi_model.hpp"
#include "robots/five_bar/five_bar_model.hpp"

namespace nacelle::experiment {

/// A study that cannot run as given (a random box with too few reachable goals, a stiffness
/// scale on a rigid loop, η beyond the torque limit): what() says which.
class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// ARCHI at one sweep point: the controller's model and settings, the simulated plant.
struct ArchiStudySetup {
  archi::ArchiModel model;
  control::ArchiControlSettings control;
  plant::ArchiPlantSettings plant;
};

/// DexTAR at one sweep point; loop_stiffness is k_eff (N/m), the plant's when compliant_loop.
struct DextarStudySetup {
  five_bar::FiveBarModel model;
  control::FiveBarControlSettings control;
  plant::FiveBarPlantParameters plant;
  double loop_stiffness = 0.0;
  bool compliant_loop = false;
};

/// A column of cells.csv: its name, the unit its numbers are in ("" a pure number or none),
/// its type ("integer", "number", "boolean": true or false, "text") and its role: "index"
/// (where the cell sits in this study), "input" (what the cell ran with: its key for reuse) or
/// "result" (what it measured).
struct StudyColumn {
  std::string name, unit, type, role;
};

/// Rows an earlier run computed, by their cells' keys (the input columns' names and values):
/// a study extended by a value reuses them instead of running them again.
class ReusableCells {
 public:
  /// The rows of a cells.csv whose columns are `columns`.
  ReusableCells(std::vector<StudyColumn> columns, const std::map<std::size_t, std::string>& rows);
  ReusableCells() = default;
  std::size_t size() const { return rows_.size(); }
  bool has(const std::string& key) const { return rows_.count(key) > 0; }
  /// The earlier row of the cell whose template row (see StudyEngine::templateRows) is
  /// `fields` under `columns`, made this study's: its index and input columns from the
  /// template, its results from the earlier row. Empty when no earlier row has that key.
  std::string reuse(const std::vector<StudyColumn>& columns,
                    const std::vector<std::string>& fields) const;

 private:
  std::vector<StudyColumn> columns_;
  std::unordered_map<std::string, std::size_t> column_index_;  ///< columns_ by name
  std::unordered_map<std::string, std::string> rows_;          ///< by key, without their newline
};

/// A cell's key: its input columns' "name=value" in name order, so that a column's position
/// does not matter.
std::string cellKey(const std::vector<StudyColumn>& columns,
                    const std::vector<std::string>& fields);
/// The same of a row of cells.csv (its newline, if any, ignored).
std::string cellKeyOfRow(const std::vector<StudyColumn>& columns, const std::string& row);

class StudyEngine {
 public:
  virtual ~StudyEngine() = default;

  virtual std::size_t groups() const = 0;
  virtual std::size_t cellsPerGroup() const = 0;
  std::size_t cells() const { return groups() * cellsPerGroup(); }

  /// The CSV rows of group `group`, cells in index order, each ending in '\n'. Depends only on
  /// the study, the robot configuration and `group`: never on threads, shards or what ran
  /// before. Safe to call from several threads at once.
  virtual std::string runGroup(std::size_t group) const = 0;

  /// The rows of group `group` as they read before it runs: index and input columns filled,
  /// results empty. Cheap (nothing is simulated).
  virtual std::vector<std::string> templateRows(std::size_t group) const = 0;

  /// The group's rows from `earlier` when it holds every cell of the group, else "".
  std::string reusedRows(std::size_t group, const std::vector<StudyColumn>& columns,
                         const ReusableCells& earlier) const;

  /// Relative cost of running `group` (its simulated time × sub-steps): the runner starts the
  /// costliest first, so that the cheap ones fill the threads' tails.
  virtual double groupCost(std::size_t group) const = 0;
};

/// The engines, the robot given at each of the sweep's points (in sweepPoints' order; one for
/// no sweep). Throw StudyError when the study does not fit the robot.
std::unique_ptr<StudyEngine> makeArchiStudy(const StudySpec& spec,
                                            std::vector<ArchiStudySetup> at_points);
std::unique_ptr<StudyEngine> makeDextarStudy(const StudySpec& spec,
                                             std::vector<DextarStudySetup> at_points);

/// cells.csv's columns for this study: the robot's, then one per swept parameter.
std::vector<StudyColumn> studyColumns(const StudySpec& spec);

/// The header line of this study's cells.csv (with its newline).
std::string studyHeader(const StudySpec& spec);

/// The fields of a row of cells.csv (no quoting: no field holds a comma).
std::vector<std::string> splitCellRow(const std::string& row);

/// A 64-bit FNV-1a hash, as 16 hex digits: the study's identity in its result folders.
std::string studyHash(const std::string& study_text, const std::string& config_text);

}  // namespace nacelle::experiment
