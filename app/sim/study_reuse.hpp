// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Result folders and what their cells were computed with. A folder's study.json says which
// study (its hash), robot, robot configuration (its text's hash) and build of nacelle-sim
// wrote it. A study extended by a value reuses an earlier folder's cells, by their keys, only
// when the robot, the configuration and the build are the same: anything else may compute a
// cell differently, and is refused for reuse, saying which.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/study_engine.hpp"

namespace nacelle::sim {

/// What decides a cell's result besides its inputs.
struct CellModel {
  std::string robot, config_hash, build;
};

/// This program's, for a study of `robot` on a configuration whose text is `config_text`.
CellModel currentCellModel(const std::string& robot, const std::string& config_text);

/// The folder's (its fields empty when an older nacelle-sim wrote it without them).
CellModel cellModelOf(const nlohmann::json& identity);

/// Why cells computed under `earlier` cannot stand for cells under `now`; "" when they can.
std::string whyNotReusable(const CellModel& earlier, const CellModel& now);

/// DIR/study.json, checked; UsageError when missing or not one.
nlohmann::json readResultIdentity(const std::filesystem::path& dir);

/// The study a result folder holds (DIR/study.yaml, parsed).
StudySpec resultStudy(const std::filesystem::path& dir);

/// The rows of result folder `dir` for reuse under `now`; UsageError saying why when its
/// cells cannot be reused (another robot, configuration or build, or not a result).
ReusableCells loadReusableCells(const std::filesystem::path& dir, const CellModel& now);

/// Moves what DIR holds of an earlier study (every file but its lock) into
/// DIR/earlier/<hash>/, a result folder of its own; returns it. Nothing is deleted.
std::filesystem::path setAsideEarlierStudy(const std::filesystem::path& dir,
                                           const std::string& hash);

}  // namespace nacelle::sim
