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
#include <vector>

#include "sim/study_file.hpp"

namespace nacelle::sim {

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

  /// Relative cost of running `group` (its simulated time × sub-steps): the runner starts the
  /// costliest first, so that the cheap ones fill the threads' tails.
  virtual double groupCost(std::size_t group) const = 0;
};

/// The study's engine on the robot configuration `config_file`; throws UsageError when the
/// configuration is refused or does not fit the study (a random box with too few reachable
/// goals, a stiffness scale on a rigid loop, η beyond the torque limit).
std::unique_ptr<StudyEngine> makeStudyEngine(const StudySpec& spec, const std::string& config_file);

/// The header line of a `robot` study's cells.csv (with its newline).
const std::string& studyHeader(const std::string& robot);

/// A column of cells.csv: its name, the unit its numbers are in ("" a pure number or none),
/// and its type ("integer", "number", "boolean": true or false, "text").
struct StudyColumn {
  const char* name;
  const char* unit;
  const char* type;
};

/// columns.json, beside cells.csv: every column of a `robot` study's rows with its unit and
/// type, in the header's order (JSON text with its newline).
std::string studyColumnsJson(const std::string& robot);

/// Complete rows of a cells.csv by cell index: the header must be the robot's, a last line
/// without its newline (a run killed while writing) is dropped. Throws UsageError naming
/// `file` when the header or a row is not one this version writes.
std::map<std::size_t, std::string> readCellRows(const std::string& file, const std::string& robot,
                                                std::size_t cells);

/// summary.json of these rows (sorted by cell index). ARCHI: counts per strategy and status,
/// peaks, and each strategy's peak against min-2's; DexTAR: crossings per sign and tracker. A
/// function of the rows alone, so a merge of shards gives the same summary as one run.
std::string studySummary(const std::string& robot, const std::map<std::size_t, std::string>& rows,
                         const std::string& hash, std::size_t expected);

/// A 64-bit FNV-1a hash, as 16 hex digits: the study's identity in its result folders.
std::string studyHash(const std::string& study_text, const std::string& config_text);

}  // namespace nacelle::sim
