// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The study engine: a StudySpec expanded into cells, each one experiment on nacelle-sim's
// experiment path, written as one fixed-precision CSV row. ARCHI: one cell one move under one
// strategy (the move check, then runArchiMove); its cells come in groups, one per move case
// (goal, duration, profile, plant draw) holding every strategy of the case, so each row can
// give its peak against min-2's of the same case. DexTAR: one cell one singularity crossing
// (runCrossing), a group of one.

#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "sim/study_file.hpp"

namespace nacelle::sim {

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
  std::unordered_map<std::string, std::string> rows_;  ///< by key, without their newline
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

/// The study's engine on the robot configuration `config_file`; throws UsageError when the
/// configuration is refused or does not fit the study (a random box with too few reachable
/// goals, a stiffness scale on a rigid loop, η beyond the torque limit), or a sweep point puts
/// a value outside the range the configuration allows (named by its study key and line).
std::unique_ptr<StudyEngine> makeStudyEngine(const StudySpec& spec, const std::string& config_file);

/// cells.csv's columns for this study: the robot's, then one per swept parameter.
std::vector<StudyColumn> studyColumns(const StudySpec& spec);

/// The header line of this study's cells.csv (with its newline).
std::string studyHeader(const StudySpec& spec);

/// columns.json, beside cells.csv: every column of the rows with its unit, type and role, in
/// the header's order (JSON text with its newline).
std::string studyColumnsJson(const StudySpec& spec);

/// Complete rows of a cells.csv by cell index: the header must be this study's, a last line
/// without its newline (a run killed while writing) is dropped. Throws UsageError naming
/// `file` when the header or a row is not one this version writes.
std::map<std::size_t, std::string> readCellRows(const std::string& file, const StudySpec& spec,
                                                std::size_t cells);

/// summary.json of these rows (sorted by cell index). ARCHI: counts per strategy and status,
/// peaks, and each strategy's peak against min-2's, and quantiles per group (move, duration,
/// profile and sweep point); DexTAR: crossings per sign and tracker (and sweep point). A
/// function of the rows alone, so a merge of shards gives the same summary as one run.
std::string studySummary(const StudySpec& spec, const std::map<std::size_t, std::string>& rows,
                         const std::string& hash, std::size_t expected);

/// A 64-bit FNV-1a hash, as 16 hex digits: the study's identity in its result folders.
std::string studyHash(const std::string& study_text, const std::string& config_text);

}  // namespace nacelle::sim
