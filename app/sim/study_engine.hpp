#pragma once
// The study engine: a StudySpec expanded into cells, one cell one simulated move under one
// strategy, run on nacelle-sim's experiment path (the move check, then runArchiMove) and
// written as one fixed-precision CSV row. Cells come in groups, one per move case (goal,
// duration, profile, plant draw), holding every strategy of the case, so that each row can give
// its peak against min-2's of the same case.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "config/archi_config.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "sim/study_file.hpp"

namespace nacelle::sim {

class StudyEngine {
 public:
  /// Expands the moves (a random set is drawn here, once, from the study seed); throws
  /// UsageError if a random box holds too few reachable poses.
  StudyEngine(const StudySpec& spec, const config::ArchiConfig& config);

  std::size_t groups() const { return groups_; }
  std::size_t cellsPerGroup() const { return cells_.size(); }
  std::size_t cells() const { return groups_ * cells_.size(); }

  /// The CSV rows of group `group`, cells in index order, each ending in '\n'. Depends only on
  /// the study, the robot configuration and `group`: never on threads, shards or what ran
  /// before. `buffer` is the caller's (one per thread), reused across cells.
  std::string runGroup(std::size_t group, experiment::MoveRun& buffer) const;

  static const std::string& header();

 private:
  struct CellKind {
    distribution::Strategy strategy;
    double preload;
  };
  StudySpec spec_;
  config::ArchiConfig config_;
  std::vector<archi::Pose> goals_;
  std::vector<CellKind> cells_;
  std::size_t groups_ = 0;
};

/// Complete rows of a cells.csv by cell index: the header must be StudyEngine's, a last line
/// without its newline (a run killed while writing) is dropped. Throws UsageError naming
/// `file` when the header or a row is not one this version writes.
std::map<std::size_t, std::string> readCellRows(const std::string& file, std::size_t cells);

/// summary.json of these rows (sorted by cell index): counts per strategy and status, peaks,
/// and each strategy's peak against min-2's. A function of the rows alone, so a merge of
/// shards gives the same summary as one run.
std::string studySummary(const std::map<std::size_t, std::string>& rows, const std::string& hash,
                         std::size_t expected);

/// A 64-bit FNV-1a hash, as 16 hex digits: the study's identity in its result folders.
std::string studyHash(const std::string& study_text, const std::string& config_text);

}  // namespace nacelle::sim
