// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A study's result files: columns.json (each column's unit, type and role), the rows of a
// cells.csv read back and checked, and summary.json.

#include <cstddef>
#include <map>
#include <string>

#include "sim/study_engine.hpp"

namespace nacelle::sim {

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

}  // namespace nacelle::sim
