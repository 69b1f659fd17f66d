// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/study_results.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/number_list.hpp"

namespace nacelle::sim {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace study_results {
namespace {

std::vector<std::string> split(const std::string& row) {
  return experiment::splitCellRow(row);
}

bool wholeNumber(const std::string& text, std::size_t& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

double numberOf(const std::string& text) {
  double value = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

/// Where column `name` sits in this study's rows.
std::size_t columnOf(const StudySpec& spec, const char* name) {
  const std::vector<StudyColumn> columns = studyColumns(spec);
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return i;
  return columns.size();
}

}  // namespace
}  // namespace study_results

using namespace study_results;

std::string studyColumnsJson(const StudySpec& spec) {
  nlohmann::ordered_json columns = nlohmann::ordered_json::array();
  for (const StudyColumn& c : studyColumns(spec))
    columns.push_back({{"name", c.name}, {"unit", c.unit}, {"type", c.type}, {"role", c.role}});
  const nlohmann::ordered_json j = {
      {"format", "nacelle-study-columns"}, {"robot", spec.robot}, {"columns", columns}};
  return j.dump(2) + "\n";
}

std::map<std::size_t, std::string> readCellRows(const std::string& file, const StudySpec& spec,
                                                std::size_t cells) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError(file + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  std::map<std::size_t, std::string> rows;
  if (all.empty()) return rows;
  const std::string header = studyHeader(spec);
  const std::size_t column_count = studyColumns(spec).size();
  if (all.compare(0, header.size(), header) != 0) {
    // A header cut short by a kill while it was written is an empty result, not a foreign file.
    if (all.find('\n') == std::string::npos && header.compare(0, all.size(), all) == 0) return rows;
    throw UsageError(file +
                     ": not a cells.csv of this study as this nacelle-sim writes it (its first "
                     "line differs: another version's, or another sweep's)");
  }
  std::size_t start = header.size(), line = 2;
  for (std::size_t end; (end = all.find('\n', start)) != std::string::npos;
       start = end + 1, ++line) {
    const std::string row = all.substr(start, end - start);
    const std::vector<std::string> fields = split(row);
    std::size_t index = 0;
    if (fields.size() != column_count || !wholeNumber(fields[0], index) || index >= cells)
      throw UsageError(file + ":" + std::to_string(line) + ": not a row of this study");
    const auto [at, fresh] = rows.emplace(index, row + "\n");
    if (!fresh && at->second != row + "\n")
      throw UsageError(file + ":" + std::to_string(line) + ": cell " + std::to_string(index) +
                       " given twice, differently");
  }
  // What follows the last newline is a row cut short: dropped, to be run again.
  return rows;
}

/// The sweep point of a row (its last `swept` fields) as "key=value, ...", "" without a sweep.
static std::string pointLabel(const StudySpec& spec, const std::vector<std::string>& f) {
  std::string label;
  const std::size_t swept = spec.sweep.parameters.size(), first = f.size() - swept;
  for (std::size_t d = 0; d < swept; ++d)
    label += (d == 0 ? "" : ", ") + spec.sweep.parameters[d].key + "=" + f[first + d];
  return label;
}

static nlohmann::json dextarSummary(const StudySpec& spec,
                                    const std::map<std::size_t, std::string>& rows) {
  using nlohmann::json;
  const auto at = [&spec](const char* name) { return columnOf(spec, name); };
  struct Stats {
    long cells = 0, crossed = 0;
    double max_torque = 0.0, max_error = 0.0, max_estimate_error = 0.0;
  };
  std::map<std::string, Stats> by;  // "coasting, sign +1"
  for (const auto& [index, row] : rows) {
    const std::vector<std::string> f = split(row.substr(0, row.size() - 1));
    const std::string point = pointLabel(spec, f);
    Stats& s = by[f[at("tracker")] + ", sign " + (f[at("sign")] == "1" ? "+1" : "-1") +
                  (point.empty() ? "" : ", " + point)];
    ++s.cells;
    // "yes" in a folder an older nacelle-sim wrote.
    s.crossed += f[at("crossed")] == "true" || f[at("crossed")] == "yes" ? 1 : 0;
    s.max_torque = std::max(s.max_torque, numberOf(f[at("max_abs_torque")]));
    s.max_error = std::max(s.max_error, numberOf(f[at("max_joint_error_deg")]));
    s.max_estimate_error = std::max(s.max_estimate_error, numberOf(f[at("max_estimate_error_mm")]));
  }
  json out = json::object();
  for (const auto& [name, s] : by)
    out[name] = {{"cells", s.cells},
                 {"crossed", s.crossed},
                 {"max_abs_torque", s.max_torque},
                 {"max_joint_error_deg", s.max_error},
                 {"max_estimate_error_mm", s.max_estimate_error}};
  return out;
}

namespace {

/// The q-quantile of sorted `v` by linear interpolation between order statistics (numpy's
/// default, R's type 7).
double quantile(const std::vector<double>& v, double q) {
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const std::size_t low = static_cast<std::size_t>(std::floor(h));
  const std::size_t high = std::min(low + 1, v.size() - 1);
  return v[low] + (h - static_cast<double>(low)) * (v[high] - v[low]);
}

/// Per move (its goal), duration and profile, each strategy's (two-arm's per preload) peak
/// force over the plant draws: min, p10, quartiles, p90, max. Not pooled across goals,
/// durations or preloads, whose peaks differ by more than a draw's.
nlohmann::ordered_json archiGroupSummaries(const StudySpec& spec,
                                           const std::map<std::size_t, std::string>& rows) {
  const std::size_t c_move = columnOf(spec, "move"), c_gx = columnOf(spec, "goal_x"),
                    c_gy = columnOf(spec, "goal_y"), c_gt = columnOf(spec, "goal_theta"),
                    c_duration = columnOf(spec, "duration"), c_profile = columnOf(spec, "profile"),
                    c_strategy = columnOf(spec, "strategy"), c_preload = columnOf(spec, "preload"),
                    c_status = columnOf(spec, "status"), c_peak = columnOf(spec, "peak");
  struct Group {
    std::vector<std::string> key;  ///< move, goal x, y, θ, duration, profile, as written
    std::map<std::string, std::vector<double>> peaks;  ///< by strategy, of the cells that ran
    std::map<std::string, long> refused;
  };
  std::map<std::vector<std::string>, Group> groups;
  std::vector<std::vector<std::string>> order;  // first seen, the rows' cell order
  for (const auto& [index, row] : rows) {
    const std::vector<std::string> f = split(row.substr(0, row.size() - 1));
    std::vector<std::string> key = {f[c_move], f[c_gx],       f[c_gy],
                                    f[c_gt],   f[c_duration], f[c_profile]};
    for (std::size_t d = 0; d < spec.sweep.parameters.size(); ++d)
      key.push_back(f[f.size() - spec.sweep.parameters.size() + d]);
    auto [it, added] = groups.try_emplace(key);
    if (added) {
      it->second.key = key;
      order.push_back(key);
    }
    std::string name = f[c_strategy];
    if (name == "two-arm" && numberOf(f[c_preload]) != 0.0) name += "@" + f[c_preload];
    if (f[c_status] == "ok")
      it->second.peaks[name].push_back(numberOf(f[c_peak]));
    else
      ++it->second.refused[name];
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const std::vector<std::string>& key : order) {
    Group& g = groups[key];
    nlohmann::ordered_json strategies = nlohmann::ordered_json::object();
    for (auto& [name, peaks] : g.peaks) {
      std::sort(peaks.begin(), peaks.end());
      nlohmann::ordered_json q;
      for (const auto& [label, at] :
           std::initializer_list<std::pair<const char*, double>>{{"min", 0.0},
                                                                 {"p10", 0.1},
                                                                 {"p25", 0.25},
                                                                 {"median", 0.5},
                                                                 {"p75", 0.75},
                                                                 {"p90", 0.9},
                                                                 {"max", 1.0}})
        q[label] = std::round(quantile(peaks, at) * 1e4) / 1e4;
      strategies[name] = {{"cells_ok", peaks.size()}, {"peak_force", q}};
    }
    for (const auto& [name, count] : g.refused) strategies[name]["cells_refused"] = count;
    nlohmann::ordered_json group = {
        {"move", std::stol(key[0])},
        {"goal", {numberOf(key[1]), numberOf(key[2]), numberOf(key[3])}},
        {"duration", numberOf(key[4])},
        {"profile", key[5]}};
    if (!spec.sweep.empty()) {
      nlohmann::ordered_json point = nlohmann::ordered_json::object();
      for (std::size_t d = 0; d < spec.sweep.parameters.size(); ++d)
        point[spec.sweep.parameters[d].key] = numberOf(key[6 + d]);
      group["sweep"] = point;
    }
    group["strategies"] = strategies;
    out.push_back(group);
  }
  return out;
}

}  // namespace

namespace {

/// What both robots' summaries begin with: the study and how many of its cells are present.
nlohmann::json summaryHead(const char* robot, const std::string& hash, std::size_t expected,
                           std::size_t present) {
  return {{"format", "nacelle-study-summary"},
          {"robot", robot},
          {"study_hash", hash},
          {"cells_expected", expected},
          {"cells_present", present},
          {"complete", present == expected}};
}

}  // namespace

std::string studySummary(const StudySpec& spec, const std::map<std::size_t, std::string>& rows,
                         const std::string& hash, std::size_t expected) {
  using nlohmann::json;
  if (spec.robot == "dextar") {
    json summary = summaryHead("dextar", hash, expected, rows.size());
    summary["by_tracker_and_sign"] = dextarSummary(spec, rows);
    return summary.dump(2) + "\n";
  }
  const std::size_t c_strategy = columnOf(spec, "strategy"), c_preload = columnOf(spec, "preload"),
                    c_status = columnOf(spec, "status"), c_peak = columnOf(spec, "peak"),
                    c_ratio = columnOf(spec, "peak_vs_min2"),
                    c_sat = columnOf(spec, "saturated_cycles"), c_margin = columnOf(spec, "margin"),
                    c_group = columnOf(spec, "group");
  struct Stats {
    std::map<std::string, long> status;
    std::vector<double> peaks, ratios;
    long saturated_cells = 0;
    double least_margin = 1e300;
  };
  std::map<std::string, Stats> by;  // "two-arm", "two-arm@50.000", "min-2", "min-inf"
  // Cases min-2 refuses that another strategy runs: where the choice decides feasibility.
  std::map<std::size_t, bool> min2_ok;
  std::map<std::string, std::map<std::size_t, bool>> ok_by_group;
  for (const auto& [index, row] : rows) {
    const std::vector<std::string> f = split(row.substr(0, row.size() - 1));
    std::string name = f[c_strategy];
    if (name == "two-arm" && numberOf(f[c_preload]) != 0.0) name += "@" + f[c_preload];
    Stats& s = by[name];
    ++s.status[f[c_status]];
    std::size_t group = 0;
    wholeNumber(f[c_group], group);
    const bool ok = f[c_status] == "ok";
    ok_by_group[name][group] = ok;
    if (name == "min-2") min2_ok[group] = ok;
    if (!ok) continue;
    s.peaks.push_back(numberOf(f[c_peak]));
    if (!f[c_ratio].empty()) s.ratios.push_back(numberOf(f[c_ratio]));
    if (numberOf(f[c_sat]) > 0) ++s.saturated_cells;
    s.least_margin = std::min(s.least_margin, numberOf(f[c_margin]));
  }
  const auto round = [](double v) { return std::round(v * 1e4) / 1e4; };
  json strategies = json::object();
  for (auto& [name, s] : by) {
    json j;
    j["status"] = s.status;
    j["cells_ok"] = s.peaks.size();
    if (!s.peaks.empty()) {
      std::sort(s.peaks.begin(), s.peaks.end());
      double sum = 0.0;
      for (const double p : s.peaks) sum += p;
      j["peak_force"] = {{"min", s.peaks.front()},
                         {"median", s.peaks[s.peaks.size() / 2]},
                         {"mean", round(sum / static_cast<double>(s.peaks.size()))},
                         {"max", s.peaks.back()}};
      j["least_margin"] = s.least_margin;
      j["cells_commanding_beyond_the_limit"] = s.saturated_cells;
    }
    if (name != "min-2" && !s.ratios.empty()) {
      std::sort(s.ratios.begin(), s.ratios.end());
      double sum = 0.0;
      long better = 0, worse = 0;
      for (const double r : s.ratios) {
        sum += r;
        better += r < 0.95 ? 1 : 0;
        worse += r > 1.05 ? 1 : 0;
      }
      j["peak_vs_min2"] = {{"cases", s.ratios.size()},
                           {"min", s.ratios.front()},
                           {"median", s.ratios[s.ratios.size() / 2]},
                           {"mean", round(sum / static_cast<double>(s.ratios.size()))},
                           {"max", s.ratios.back()},
                           {"cases_5pct_lower", better},
                           {"cases_5pct_higher", worse}};
    }
    if (name != "min-2" && !min2_ok.empty()) {
      long rescued = 0;
      for (const auto& [group, ok] : ok_by_group[name])
        if (ok && min2_ok.count(group) && !min2_ok[group]) ++rescued;
      j["cases_min2_refuses_this_runs"] = rescued;
    }
    strategies[name] = j;
  }
  json summary = summaryHead("archi", hash, expected, rows.size());
  summary["strategies"] = strategies;
  summary["by_group"] = archiGroupSummaries(spec, rows);
  return summary.dump(2) + "\n";
}

}  // namespace nacelle::sim
