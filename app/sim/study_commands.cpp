// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/study_commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "config/text_file.hpp"
#include "plots/crossing_figures.hpp"
#include "plots/study_figures.hpp"
#include "plots/sweep_figure.hpp"
#include "sim/folder_lock.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"
#include "sim/progress.hpp"
#include "sim/study_engine.hpp"
#include "sim/study_file.hpp"
#include "sim/study_results.hpp"
#include "sim/study_reuse.hpp"

namespace nacelle::sim {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace study_commands {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Set by SIGINT: workers take no new group, the ones in flight finish and are written.
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) {
  g_interrupted = 1;
}

struct StudyOptions {
  std::string config;
  std::string file, out, shard = "0/1", reuse;
  int jobs = 0;
  bool quiet = false, dry_run = false;
};

struct PlotOptions {
  std::string dir, out;
};

struct MergeOptions {
  std::string out;
  std::vector<std::string> dirs;
};

/// Writes `text` to `file` through a temporary and a rename: a kill leaves the old or the new.
void writeAtomically(const fs::path& file, const std::string& text) {
  const fs::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw UsageError(temporary.string() + ": cannot write");
  }
  std::error_code error;
  fs::rename(temporary, file, error);
  if (error) throw UsageError(file.string() + ": cannot write (" + error.message() + ")");
}

std::string sortedCsv(const StudySpec& spec, const std::map<std::size_t, std::string>& rows) {
  std::string text = studyHeader(spec);
  for (const auto& [index, row] : rows) text += row;
  return text;
}

std::vector<std::string> csvFields(const std::string& line, std::size_t count);

/// The rows as JSON lines (cells.jsonl beside cells.csv, for pandas, jq and the like): one
/// object a cell, the header's names as keys, numbers as numbers, true and false as booleans,
/// an empty field as null.
std::string cellsJsonLines(const StudySpec& spec, const std::map<std::size_t, std::string>& rows) {
  std::string header = studyHeader(spec);
  header.pop_back();  // its newline
  const std::vector<std::string> keys = csvFields(header, 1000);
  std::string text;
  for (const auto& [index, row] : rows) {
    const std::vector<std::string> fields =
        csvFields(row.substr(0, row.find_last_not_of("\r\n") + 1), keys.size());
    nlohmann::ordered_json cell = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < keys.size() && i < fields.size(); ++i) {
      const std::string& f = fields[i];
      char* end = nullptr;
      if (f.empty()) {
        cell[keys[i]] = nullptr;
      } else if (f == "true" || f == "false") {
        cell[keys[i]] = f == "true";
      } else if (const long long n = std::strtoll(f.c_str(), &end, 10); *end == '\0') {
        cell[keys[i]] = n;
      } else if (const double x = std::strtod(f.c_str(), &end); *end == '\0' && std::isfinite(x)) {
        cell[keys[i]] = x;
      } else {
        cell[keys[i]] = f;
      }
    }
    text += cell.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  }
  return text;
}

/// "I/N" with 0 ≤ I < N.
void parseShard(const std::string& text, std::size_t& index, std::size_t& count) {
  const std::size_t slash = text.find('/');
  long i = -1, n = 0;
  char* end = nullptr;
  if (slash != std::string::npos) {
    i = std::strtol(text.c_str(), &end, 10);
    if (end != text.c_str() + slash) i = -1;
    n = std::strtol(text.c_str() + slash + 1, &end, 10);
    if (*end != '\0' || slash + 1 == text.size()) n = 0;
  }
  if (i < 0 || n < 1 || i >= n || n > 100000)
    throw UsageError("--shard: expected I/N with 0 <= I < N, got '" + text + "'");
  index = static_cast<std::size_t>(i);
  count = static_cast<std::size_t>(n);
}

json readIdentity(const fs::path& dir) {
  return readResultIdentity(dir);
}

/// How many of `earlier`'s cells are none of this study's.
std::size_t cellsLeftOut(const StudyEngine& engine, const StudySpec& spec,
                         const ReusableCells& earlier) {
  const std::vector<StudyColumn> columns = studyColumns(spec);
  std::set<std::string> found;
  for (std::size_t g = 0; g < engine.groups() && found.size() < earlier.size(); ++g)
    for (const std::string& row : engine.templateRows(g)) {
      const std::string key = cellKeyOfRow(columns, row);
      if (earlier.has(key)) found.insert(key);
    }
  return earlier.size() - found.size();
}

/// The folder's identity: a new folder gets this study's (and its study file); a folder that
/// holds a merge, or rows without an identity, is refused. A folder holding an earlier version
/// of the study (another hash) on the same robot configuration and build is set aside into
/// DIR/earlier/<hash>/, whose cells the run then reuses: that folder is returned ("" if none).
fs::path claimFolder(const fs::path& dir, const StudyOptions& o, const std::string& study_text,
                     const std::string& hash, const StudySpec& spec, const StudyEngine& engine,
                     const fs::path& config_file, const CellModel& model) {
  const fs::path identity_file = dir / "study.json";
  fs::path earlier;
  if (fs::exists(identity_file)) {
    const json identity = readIdentity(dir);
    if (identity.value("merged", false))
      throw UsageError("--out: " + o.out +
                       " holds a merge of shards: not a run to resume, give another folder");
    if (identity["study_hash"].get<std::string>() == hash) return {};
    const std::string other = "--out: " + o.out + " holds the results of another study (hash " +
                              identity["study_hash"].get<std::string>() + ", this one " + hash +
                              ")";
    const std::string why = whyNotReusable(cellModelOf(identity), model);
    if (!why.empty())
      throw UsageError(other + ", whose cells cannot be reused: " + why + "; give another folder");
    // An extension (every cell there is one of this study's) continues in the folder; a study
    // that leaves some of them out is another, which only a new folder takes (--reuse).
    const std::size_t left_out = cellsLeftOut(engine, spec, loadReusableCells(dir, model));
    if (left_out > 0)
      throw UsageError(other + ": " + std::to_string(left_out) +
                       " of its cells are not cells of this one; give another folder (with "
                       "--reuse " +
                       o.out + " to take the cells they share)");
    earlier = setAsideEarlierStudy(dir, identity["study_hash"].get<std::string>());
    if (!o.quiet)
      std::fprintf(stderr, "study: %s held an earlier version of this study: moved to %s\n",
                   o.out.c_str(), earlier.string().c_str());
  } else if (fs::exists(dir / "cells.csv") && fs::file_size(dir / "cells.csv") > 0) {
    // Rows without an identity may be any study's: not mixed with this one's.
    throw UsageError("--out: " + o.out +
                     " holds a cells.csv but no study.json: not resumable, give another folder");
  }
  // The study and robot file beside the results: what they are results of.
  writeAtomically(dir / "study.yaml", study_text);
  writeAtomically(identity_file, json{{"format", "nacelle-study-result"},
                                      {"study_hash", hash},
                                      {"robot", spec.robot},
                                      {"study", fs::absolute(o.file).string()},
                                      {"robot_config", fs::absolute(config_file).string()},
                                      {"robot_config_hash", model.config_hash},
                                      {"build", model.build},
                                      {"cells", engine.cells()},
                                      {"groups", engine.groups()},
                                      {"cells_per_group", engine.cellsPerGroup()},
                                      {"sweep_points", spec.sweep.pointCount()}}
                                         .dump(2) +
                                     "\n");
  return earlier;
}

/// Takes out of `todo` the groups whose every cell `earlier` holds, their rows into `rows`;
/// the number of cells reused.
std::size_t reuseGroups(const StudyEngine& engine, const StudySpec& spec,
                        const ReusableCells& earlier, std::vector<std::size_t>& todo,
                        std::map<std::size_t, std::string>& rows) {
  if (earlier.size() == 0) return 0;
  const std::vector<StudyColumn> columns = studyColumns(spec);
  std::vector<std::size_t> still;
  std::size_t reused = 0;
  for (const std::size_t g : todo) {
    const std::string group_rows = engine.reusedRows(g, columns, earlier);
    if (group_rows.empty()) {
      still.push_back(g);
      continue;
    }
    std::size_t k = g * engine.cellsPerGroup();
    for (std::size_t start = 0, end; (end = group_rows.find('\n', start)) != std::string::npos;
         start = end + 1)
      rows[k++] = group_rows.substr(start, end - start + 1);
    reused += engine.cellsPerGroup();
  }
  todo = std::move(still);
  return reused;
}

/// "3 min 20 s" of `seconds`.
std::string duration(double seconds) {
  char text[64];
  if (seconds < 60.0)
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  else if (seconds < 3600.0)
    std::snprintf(text, sizeof text, "%d min %02d s", static_cast<int>(seconds / 60.0),
                  static_cast<int>(seconds) % 60);
  else
    std::snprintf(text, sizeof text, "%d h %02d min", static_cast<int>(seconds / 3600.0),
                  static_cast<int>(seconds / 60.0) % 60);
  return text;
}

/// --dry-run: the study's size and an estimate of its time on this machine, from some of its
/// groups run here (evenly spread over the study, more until they took a tenth of a second),
/// scaled by every group's cost and the threads. Writes nothing.
void printPlan(const StudyEngine& engine, const StudySpec& spec, std::size_t shard,
               std::size_t shards, unsigned jobs) {
  std::vector<std::size_t> mine;
  double total = 0.0;
  for (std::size_t g = shard; g < engine.groups(); g += shards) {
    mine.push_back(g);
    total += engine.groupCost(g);
  }
  std::printf("study: %zu cells in %zu groups of %zu", engine.cells(), engine.groups(),
              engine.cellsPerGroup());
  if (!spec.sweep.empty()) {
    const char* design = spec.sweep.design == SweepDesign::kGrid    ? "grid"
                         : spec.sweep.design == SweepDesign::kSobol ? "Sobol design"
                                                                    : "Latin hypercube";
    std::printf(" (%zu sweep points, %s over", spec.sweep.pointCount(), design);
    for (const SweepParameter& p : spec.sweep.parameters) std::printf(" %s", p.key.c_str());
    std::printf(")");
  }
  std::printf("\n");
  if (shards > 1)
    std::printf("study: this shard (%zu/%zu): %zu groups\n", shard, shards, mine.size());
  if (mine.empty()) return;
  std::set<std::size_t> timed;
  double timed_cost = 0.0, seconds = 0.0;
  for (std::size_t k = std::min<std::size_t>(8, mine.size());; k *= 2) {
    for (std::size_t i = 0; i < k; ++i) {
      const std::size_t g = mine[i * mine.size() / k];
      if (!timed.insert(g).second) continue;
      const auto start = std::chrono::steady_clock::now();
      (void)engine.runGroup(g);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      timed_cost += engine.groupCost(g);
    }
    if (seconds >= 0.1 || k >= mine.size() || k >= 512) break;
  }
  const double threads = std::min<double>(jobs, static_cast<double>(mine.size()));
  const double estimate = seconds / timed_cost * total / threads;
  std::printf(
      "study: about %s on %u threads of this machine (%zu groups timed: %.2f s); "
      "nothing written\n",
      duration(estimate).c_str(), static_cast<unsigned>(threads), timed.size(), seconds);
}

/// The groups of this shard still to run, costliest first, and what the folder's rows already
/// hold (`done` of `expected` cells). Incomplete groups' rows are dropped from `rows`.
std::vector<std::size_t> groupsToRun(const StudyEngine& engine, std::size_t shard,
                                     std::size_t shards, std::map<std::size_t, std::string>& rows,
                                     std::size_t& expected, std::size_t& done) {
  const std::size_t per_group = engine.cellsPerGroup();
  std::vector<std::size_t> todo;
  expected = 0;
  done = 0;
  for (std::size_t g = 0; g < engine.groups(); ++g) {
    if (g % shards != shard) continue;
    expected += per_group;
    bool complete = true;
    for (std::size_t k = 0; k < per_group; ++k)
      complete = complete && rows.count(g * per_group + k) > 0;
    if (complete) {
      done += per_group;
    } else {
      for (std::size_t k = 0; k < per_group; ++k) rows.erase(g * per_group + k);
      todo.push_back(g);
    }
  }
  // The costliest groups first (stable: equal costs keep the index order), so the cheap ones
  // fill the threads' tails instead of one thread running the longest alone at the end. Rows
  // are written in index order at the end whatever the order they ran in.
  {
    std::vector<std::pair<double, std::size_t>> costly;
    costly.reserve(todo.size());
    for (const std::size_t g : todo) costly.emplace_back(engine.groupCost(g), g);
    std::stable_sort(costly.begin(), costly.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = costly[i].second;
  }
  return todo;
}

/// Runs `todo` on `jobs` threads, each group's rows appended to `sink` as one write and a
/// flush (a kill loses the groups in flight, no more); the first failure stops every thread
/// and is thrown. The cells run and the threads used.
std::pair<std::size_t, unsigned> runGroups(const StudyEngine& engine,
                                           const std::vector<std::size_t>& todo, unsigned jobs,
                                           std::FILE* sink, const fs::path& csv,
                                           Progress& progress) {
  const std::size_t per_group = engine.cellsPerGroup();
  std::mutex lock;  // the sink, the progress and the first failure
  std::exception_ptr failure;
  std::atomic<std::size_t> next{0};
  std::size_t ran = 0;
  const auto worker = [&] {
    for (;;) {
      if (g_interrupted) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      try {
        const std::string group_rows = engine.runGroup(todo[i]);
        const std::lock_guard<std::mutex> guard(lock);
        // One write and a flush per group: a kill loses the groups in flight, no more.
        if (std::fwrite(group_rows.data(), 1, group_rows.size(), sink) != group_rows.size() ||
            std::fflush(sink) != 0)
          throw UsageError(csv.string() + ": cannot write");
        ran += per_group;
        progress.step(per_group);
      } catch (...) {
        const std::lock_guard<std::mutex> guard(lock);
        if (!failure) failure = std::current_exception();
        g_interrupted = 1;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  const unsigned threads =
      std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(todo.size())));
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return {ran, threads};
}

void runStudy(const StudyOptions& o) {
  if (o.file.empty()) throw UsageError("study: FILE is required (or: study merge OUT DIR...)");
  if (o.out.empty() && !o.dry_run) throw UsageError("study: --out DIR is required");
  std::size_t shard = 0, shards = 1;
  parseShard(o.shard, shard, shards);
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  if (o.jobs < 0 || o.jobs > 1024) throw UsageError("--jobs: expected 1 to 1024 (0: every core)");
  const unsigned jobs = o.jobs == 0 ? hardware : static_cast<unsigned>(o.jobs);

  std::string study_text, config_text;
  StudySpec spec;
  fs::path config_file;
  try {
    study_text = config::readTextFile(o.file, "study file");
    spec = parseStudy(study_text, o.file);
    config_file = o.config.empty() ? config::defaultRobotConfig(spec.robot) : fs::path(o.config);
    config_text = config::readTextFile(config_file, "robot configuration");
  } catch (const config::ConfigError& e) {
    throw UsageError(e.what());
  }
  const std::unique_ptr<StudyEngine> made = makeStudyEngine(spec, config_file.string());
  const StudyEngine& engine = *made;
  const std::string& robot = spec.robot;
  const std::string hash = studyHash(study_text, config_text);
  const CellModel model = currentCellModel(robot, config_text);
  if (o.dry_run) return printPlan(engine, spec, shard, shards, jobs);
  // Checked before the folder is touched: a --reuse that cannot be is refused with nothing
  // written.
  ReusableCells earlier;
  if (!o.reuse.empty()) earlier = loadReusableCells(o.reuse, model);

  const fs::path dir = o.out;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + o.out + "'");
  // Held until this run has written its last row: a second run into the folder is refused.
  const FolderLock folder_lock(dir, "--out");
  const fs::path set_aside =
      claimFolder(dir, o, study_text, hash, spec, engine, config_file, model);
  if (!set_aside.empty() && o.reuse.empty()) earlier = loadReusableCells(set_aside, model);
  // Resume: the complete groups already in cells.csv stay, anything else is run (again). The
  // file is rewritten first, so a half-written row or group from a kill is gone before new
  // rows follow it.
  const fs::path csv = dir / "cells.csv";
  std::map<std::size_t, std::string> rows;
  if (fs::exists(csv)) rows = readCellRows(csv.string(), spec, engine.cells());
  std::size_t expected = 0, done = 0;
  std::vector<std::size_t> todo = groupsToRun(engine, shard, shards, rows, expected, done);
  const std::size_t per_group = engine.cellsPerGroup();
  // An extended study's cells that an earlier run computed: taken, not run again.
  const std::size_t reused = reuseGroups(engine, spec, earlier, todo, rows);
  done += reused;
  if (reused > 0 && !o.quiet)
    std::fprintf(stderr,
                 "study: %zu of %zu cells reused from %s (same robot configuration "
                 "and build)\n",
                 reused, expected, (o.reuse.empty() ? set_aside.string() : o.reuse).c_str());
  // Rows of other shards' groups run into the same folder are kept: they are this study's.
  writeAtomically(csv, sortedCsv(spec, rows));

  std::FILE* sink = std::fopen(csv.string().c_str(), "ab");
  if (!sink) throw UsageError(csv.string() + ": cannot append");
  if (!o.quiet && done > reused)
    std::fprintf(stderr, "study: resuming, %zu of %zu cells already in %s\n", done - reused,
                 expected, csv.string().c_str());

  g_interrupted = 0;
  struct sigaction action {
  }, previous{};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &previous);

  Progress progress("study", expected, done, o.quiet);
  const auto start = std::chrono::steady_clock::now();
  std::pair<std::size_t, unsigned> ran_threads{0, 0};
  std::exception_ptr failure;
  try {
    ran_threads = runGroups(engine, todo, jobs, sink, csv, progress);
  } catch (...) {
    failure = std::current_exception();
  }
  const auto [ran, threads] = ran_threads;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fclose(sink);
  ::sigaction(SIGINT, &previous, nullptr);
  progress.stop();
  if (failure) std::rethrow_exception(failure);

  // Rows were appended as groups finished; in index order the file is the same whatever the
  // threads did.
  rows = readCellRows(csv.string(), spec, engine.cells());
  writeAtomically(csv, sortedCsv(spec, rows));
  std::map<std::size_t, std::string> mine;
  for (const auto& [index, row] : rows)
    if ((index / per_group) % shards == shard) mine.emplace(index, row);
  writeAtomically(dir / "cells.jsonl", cellsJsonLines(spec, rows));
  writeAtomically(dir / "columns.json", studyColumnsJson(spec));
  writeAtomically(dir / "summary.json", studySummary(spec, mine, hash, expected));
  if (!o.quiet || g_interrupted)
    std::fprintf(stderr,
                 "study: %zu cells run in %.2f s (%.1f cells/s, %u jobs); %zu of %zu in %s\n", ran,
                 wall, wall > 0 ? static_cast<double>(ran) / wall : 0.0, threads, mine.size(),
                 expected, dir.string().c_str());
  if (g_interrupted) {
    std::fprintf(stderr, "study: interrupted; run the same command again to resume\n");
    throw ExitCode{130};
  }
}

void runMerge(const MergeOptions& o) {
  if (o.dirs.empty()) throw UsageError("study merge: give OUT and at least one DIR");
  json first;
  StudySpec spec;
  std::map<std::size_t, std::string> rows;
  for (const std::string& dir : o.dirs) {
    const json identity = readIdentity(dir);
    if (first.is_null()) {
      first = identity;
      spec = resultStudy(dir);
    } else if (identity["study_hash"] != first["study_hash"] ||
               identity["cells"] != first["cells"] || identity["robot"] != first["robot"]) {
      throw UsageError("study merge: " + dir + " holds another study (hash " +
                       identity["study_hash"].get<std::string>() + ") than " + o.dirs.front() +
                       " (hash " + first["study_hash"].get<std::string>() + ")");
    }
    const fs::path csv = fs::path(dir) / "cells.csv";
    if (!fs::exists(csv)) throw UsageError("study merge: " + dir + ": no cells.csv");
    for (auto& [index, row] : readCellRows(csv.string(), spec, first["cells"].get<std::size_t>())) {
      const auto [at, fresh] = rows.emplace(index, row);
      if (!fresh && at->second != row)
        throw UsageError("study merge: cell " + std::to_string(index) + " differs between " +
                         "shards (" + dir + ")");
    }
  }
  const std::size_t cells = first["cells"].get<std::size_t>();
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < cells; ++i)
    if (!rows.count(i)) missing.push_back(i);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 20; ++k)
      list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing.size() > 20) list += ", ...";
    throw UsageError("study merge: " + std::to_string(missing.size()) + " of " +
                     std::to_string(cells) + " cells missing: " + list +
                     " (run their shards, or resume them, first)");
  }
  const fs::path out = o.out;
  std::error_code error;
  fs::create_directories(out, error);
  if (error || !fs::is_directory(out))
    throw UsageError("study merge: cannot create directory '" + o.out + "'");
  const FolderLock folder_lock(out, "study merge");
  const std::string hash = first["study_hash"].get<std::string>();
  const std::string robot = first["robot"].get<std::string>();
  // OUT is new, or an earlier merge of this same study: never a run's folder or another
  // study's, whose results a merge would replace.
  for (const std::string& dir : o.dirs)
    if (fs::equivalent(out, dir, error))
      throw UsageError("study merge: OUT " + o.out + " is one of the folders merged");
  if (fs::exists(out / "study.json")) {
    const json there = readIdentity(out.string());
    if (there["study_hash"] != first["study_hash"])
      throw UsageError("study merge: " + o.out + " holds another study's results (hash " +
                       there["study_hash"].get<std::string>() + "): give another folder");
    if (!there.value("merged", false))
      throw UsageError("study merge: " + o.out +
                       " holds a run of this study, not a merge: give another folder");
  } else if (fs::exists(out / "cells.csv")) {
    throw UsageError("study merge: " + o.out +
                     " holds a cells.csv but no study.json: give another folder");
  }
  json identity = first;
  identity["merged"] = true;
  identity["merged_from"] = o.dirs;
  writeAtomically(out / "study.json", identity.dump(2) + "\n");
  // The study file too, so the merged folder plots as a run's does.
  const fs::path study_yaml = fs::path(o.dirs.front()) / "study.yaml";
  if (fs::exists(study_yaml))
    writeAtomically(out / "study.yaml", config::readTextFile(study_yaml, "study file"));
  writeAtomically(out / "cells.csv", sortedCsv(spec, rows));
  writeAtomically(out / "cells.jsonl", cellsJsonLines(spec, rows));
  writeAtomically(out / "columns.json", studyColumnsJson(spec));
  writeAtomically(out / "summary.json", studySummary(spec, rows, hash, cells));
  std::fprintf(stderr, "study merge: %zu cells from %zu folders into %s\n", cells, o.dirs.size(),
               o.out.c_str());
}

/// Splits one CSV line of cells.csv (no quoting: its texts hold no commas but `detail`, last).
std::vector<std::string> csvFields(const std::string& line, std::size_t count) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (fields.size() + 1 < count) {
    const std::size_t comma = line.find(',', at);
    if (comma == std::string::npos) break;
    fields.push_back(line.substr(at, comma - at));
    at = comma + 1;
  }
  fields.push_back(line.substr(at));
  return fields;
}

/// The workspace maps of an ARCHI study's result folder: one figure per duration and profile,
/// each goal's peak against min-2's for min-inf and two-arm (the first plant draw).
/// A cell of a workspace map: its status and its peak against min-2's.
struct PlotCell {
  std::string status;
  double ratio = 0.0;
};
/// (duration, profile, goal θ) → goal (x, y) → strategy → its cell.
using WorkspaceCells =
    std::map<std::tuple<std::string, std::string, std::string>,
             std::map<std::pair<double, double>, std::map<std::string, PlotCell>>>;
/// (duration, profile) → strategy → every draw's (peak, ratio), for the uncertainty figure.
/// By (duration, profile, move — "" when pooled over the moves): by strategy (two-arm's per
/// preload, "two-arm @ 50 N"), each draw's peak and its ratio to min-2's.
using PeakSpreads = std::map<std::tuple<std::string, std::string, std::string>,
                             std::map<std::string, std::vector<std::pair<double, double>>>>;

/// A study with more moves than this draws one figure of its peaks per duration and profile,
/// pooled over the moves (said in its subtitle), instead of one a move.
constexpr std::size_t kPeakFiguresPerMove = 8;

/// cells.csv's header from `lines` into `header`, and each column's place; UsageError if one
/// of `needed` is missing (a folder of another version).
std::map<std::string, std::size_t> plotColumns(std::istringstream& lines, const fs::path& dir,
                                               std::initializer_list<const char*> needed,
                                               std::vector<std::string>& header) {
  std::string line;
  std::getline(lines, line);
  header = csvFields(line, 1000);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char* need : needed)
    if (!column.count(need))
      throw UsageError("study plot: " + (dir / "cells.csv").string() + " has no column " + need);
  return column;
}

/// The cells of a result's cells.csv (`text`), into the maps' and the distributions' shapes; a
/// map only of goals from one start on a grid of at least 2 × 2.
void readPlotCells(const std::string& text, const fs::path& dir, const StudySpec& spec,
                   WorkspaceCells& figures, PeakSpreads& spreads) {
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> header;
  std::map<std::string, std::size_t> column =
      plotColumns(lines, dir,
                  {"move", "goal_x", "goal_y", "goal_theta", "duration", "profile", "sample",
                   "strategy", "preload", "status", "peak", "peak_vs_min2"},
                  header);
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = csvFields(line, header.size());
    if (f.size() < header.size()) continue;  // a row cut short: not a cell
    std::string strategy = f[column["strategy"]];
    if (strategy == "two-arm" && std::strtod(f[column["preload"]].c_str(), nullptr) != 0.0)
      strategy += " @ " +
                  std::to_string(std::lround(std::strtod(f[column["preload"]].c_str(), nullptr))) +
                  " N";
    if (spec.samples > 1 && f[column["status"]] == "ok")
      spreads[{f[column["duration"]], f[column["profile"]], f[column["move"]]}][strategy]
          .emplace_back(std::strtod(f[column["peak"]].c_str(), nullptr),
                        f[column["peak_vs_min2"]].empty()
                            ? std::nan("")
                            : std::strtod(f[column["peak_vs_min2"]].c_str(), nullptr));
    if (f[column["sample"]] != "0" || !spec.pairs.empty()) continue;
    const double x = std::strtod(f[column["goal_x"]].c_str(), nullptr);
    const double y = std::strtod(f[column["goal_y"]].c_str(), nullptr);
    PlotCell c{f[column["status"]], std::strtod(f[column["peak_vs_min2"]].c_str(), nullptr)};
    if (f[column["peak_vs_min2"]].empty()) c.ratio = std::nan("");
    figures[{f[column["duration"]], f[column["profile"]], f[column["goal_theta"]]}][{x, y}]
           [f[column["strategy"]]] = c;
  }
  // One figure a move when there are few (a goal's peaks are not another's); pooled over the
  // moves when there is one, or too many to draw each.
  std::set<std::string> moves;
  for (const auto& [key, strategies] : spreads) moves.insert(std::get<2>(key));
  if (moves.size() == 1 || moves.size() > kPeakFiguresPerMove) {
    // The key says how many it pools ("" for the one move's): its subtitle says so.
    const std::string all = moves.size() > 1 ? "all " + std::to_string(moves.size()) : "";
    PeakSpreads pooled;
    for (auto& [key, strategies] : spreads)
      for (auto& [name, draws] : strategies) {
        auto& into = pooled[{std::get<0>(key), std::get<1>(key), all}][name];
        into.insert(into.end(), draws.begin(), draws.end());
      }
    spreads = std::move(pooled);
  }
  // The robustness study has one goal; the distribution needs plant draws.
  for (auto it = figures.begin(); it != figures.end();) {
    std::set<double> xs, ys;
    for (const auto& [xy, strategies] : it->second) {
      xs.insert(xy.first);
      ys.insert(xy.second);
    }
    it = xs.size() < 2 || ys.size() < 2 ? figures.erase(it) : std::next(it);
  }
}

/// Writes one figure by `draw` (its PNG `file` and the SVG beside it), a failure to write as
/// study plot's bad input, and prints both paths: what every figure of study plot does.
template <class Draw>
void writeStudyFigure(const fs::path& file, Draw draw) {
  try {
    draw(file);
  } catch (const std::exception& e) {
    throw UsageError(std::string("study plot: ") + e.what());
  }
  std::printf("%s\n%s\n", file.c_str(), fs::path(file).replace_extension(".svg").c_str());
}

/// One figure per (duration, profile): each strategy's peaks over the plant draws.
void drawPeakDistributions(const fs::path& out, const StudySpec& spec, const PeakSpreads& spreads) {
  for (const auto& [key, strategies] : spreads) {
    const auto& [duration, profile, move] = key;
    ui::PeakDistribution d;
    d.title = "How robust is each strategy? Peak drive force over the plant draws";
    std::size_t cells = 0;
    // The study's order, two-arm's preloads after two-arm.
    for (const distribution::Strategy s : spec.strategies) {
      const std::string name(distribution::strategyName(s));
      for (const auto& [label, draws] : strategies) {
        if (label != name && label.rfind(name + " @", 0) != 0) continue;
        d.strategies.push_back(label);
        d.peaks.emplace_back();
        d.ratios.emplace_back();
        for (const auto& [peak, ratio] : draws) {
          d.peaks.back().push_back(peak);
          d.ratios.back().push_back(ratio);
        }
        cells += draws.size();
      }
    }
    const bool pooled = move.rfind("all ", 0) == 0;
    const std::string which = move.empty() ? std::string()
                              : pooled     ? ", pooled over " + move.substr(4) + " moves"
                                           : ", move " + move;
    d.subtitle = "ARCHI, " + duration.substr(0, 5) + " s " + profile + which + ", " +
                 std::to_string(spec.samples) + " draws per move; " + std::to_string(cells) +
                 " cells that ran (a refused move is not drawn)";
    const fs::path file = out / ("peaks-" + duration.substr(0, 5) + "s-" + profile +
                                 (move.empty() || pooled ? "" : "-move" + move) + ".png");
    writeStudyFigure(file, [&](const fs::path& f) { ui::writePeakDistribution(f, d); });
  }
}

/// One workspace map per (duration, profile, goal θ): min-inf's and two-arm's peak against
/// min-2's, goal by goal.
void drawWorkspaceMaps(const fs::path& out, const StudySpec& spec, const WorkspaceCells& figures) {
  for (const auto& [key, goals] : figures) {
    ui::WorkspaceMap map;
    map.strategies = {"min-inf", "two-arm"};
    map.start_x = spec.start[0];
    map.start_y = spec.start[1];
    map.title = "Where does min-∞ pay off? Peak drive force against min-2's, goal by goal";
    map.subtitle = "ARCHI, from (" + std::to_string(spec.start[0]).substr(0, 5) + ", " +
                   std::to_string(spec.start[1]).substr(0, 6) +
                   ") to goals at θ = " + std::get<2>(key).substr(0, 5) + " rad, " +
                   std::get<0>(key).substr(0, 5) + " s " + std::get<1>(key) +
                   "; u unreachable, s over a drive's speed, f over its force";
    for (const auto& [xy, strategies] : goals) {
      ui::WorkspaceGoal g;
      g.x = xy.first;
      g.y = xy.second;
      g.ran = true;
      for (const std::string& s : map.strategies) {
        const auto it = strategies.find(s);
        const auto min2 = strategies.find("min-2");
        const bool ok = it != strategies.end() && it->second.status == "ok" &&
                        min2 != strategies.end() && min2->second.status == "ok";
        if (!ok) {
          g.ran = false;
          if (g.status.empty())
            g.status = it != strategies.end() && it->second.status != "ok" ? it->second.status
                       : min2 != strategies.end()                          ? min2->second.status
                                                                           : "missing";
        }
        g.ratio_to_min2.push_back(ok ? it->second.ratio : std::nan(""));
      }
      map.goals.push_back(g);
    }
    const fs::path file =
        out / ("workspace-" + std::get<0>(key).substr(0, 5) + "s-" + std::get<1>(key) + "-theta" +
               std::get<2>(key).substr(0, 5) + ".png");
    writeStudyFigure(file, [&](const fs::path& f) { ui::writeWorkspaceMap(f, map); });
  }
}

/// A DexTAR study's figures: per tracker (and stiffness scale, when the study sweeps
/// durations too), the crossing map of `run dextar-crossing-map` — crossed or not and the
/// platform's worst error, crossing speed (or k_eff) against |η|, both signs of η side by side.
void drawDextarMaps(const std::string& text, const fs::path& dir, const fs::path& out_dir,
                    const StudySpec& spec) {
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> header;
  std::map<std::string, std::size_t> column =
      plotColumns(lines, dir,
                  {"duration", "crossing_speed", "magnitude", "sign", "stiffness_scale", "tracker",
                   "crossed", "max_position_error_mm", "max_joint_error_deg"},
                  header);
  const bool by_stiffness = spec.durations.size() == 1 && spec.stiffness_scales.size() > 1;
  // Figure (tracker, scale or "") → row (sign, scale, duration) → magnitude → the cell.
  using Row = std::tuple<int, double, double>;
  std::map<std::pair<std::string, std::string>,
           std::map<Row, std::map<double, experiment::CrossingSummary>>>
      figures;
  std::map<Row, double> speeds;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = csvFields(line, header.size());
    if (f.size() < header.size()) continue;  // a row cut short: not a cell
    const auto number = [&](const char* name) {
      return std::strtod(f[column[name]].c_str(), nullptr);
    };
    experiment::CrossingSummary cell;
    cell.crossed = f[column["crossed"]] == "true" || f[column["crossed"]] == "yes";
    cell.max_position_error_mm = number("max_position_error_mm");
    cell.max_joint_error_deg = number("max_joint_error_deg");
    cell.crossing_speed = number("crossing_speed");
    const std::string scale = by_stiffness || spec.stiffness_scales.size() == 1
                                  ? std::string()
                                  : f[column["stiffness_scale"]];
    const Row row{static_cast<int>(number("sign")), number("stiffness_scale"), number("duration")};
    figures[{f[column["tracker"]], scale}][row][number("magnitude")] = cell;
    speeds[row] = cell.crossing_speed;
  }
  if (figures.empty()) throw UsageError("study plot: " + dir.string() + ": no cell to draw");
  const fs::path out = prepareDir(out_dir, "--plots");
  OffscreenGui gui;
  for (const auto& [key, rows] : figures) {
    ui::CrossingMap map;
    map.magnitudes = spec.eta_magnitudes;
    map.rows_by_stiffness = by_stiffness;
    map.subtitle = "the study's crossings, " + key.first + " tracker" +
                   (key.second.empty() ? std::string() : ", k_eff × " + key.second.substr(0, 5));
    // The map's order: sign +1 first, then −1; by speed (or stiffness) within.
    for (const int sign : {1, -1})
      for (const auto& [row, cells] : rows) {
        if (std::get<0>(row) != sign || cells.size() != map.magnitudes.size()) continue;
        ui::CrossingMapRow r;
        r.sign = sign;
        r.stiffness_scale = std::get<1>(row);
        r.duration = std::get<2>(row);
        r.crossing_speed = speeds[row];
        for (const double m : map.magnitudes)
          if (const auto it = cells.find(m); it != cells.end()) r.cells.push_back(it->second);
        if (r.cells.size() == map.magnitudes.size()) map.rows.push_back(r);  // a complete row
      }
    const fs::path file =
        out / ("crossing-" + key.first +
               (key.second.empty() ? "" : "-k" + key.second.substr(0, 5)) + ".png");
    writeStudyFigure(file, [&](const fs::path& f) { ui::writeCrossingMap(f, map); });
  }
}

/// A swept study's figure: each cell's measure against each swept parameter (ARCHI: the peak
/// drive force of the cells that ran, by strategy; DexTAR: the largest joint error, by
/// tracker, hollow where the crossing was blocked).
void drawSweepFigure(const std::string& text, const fs::path& dir, const fs::path& out_dir,
                     const StudySpec& spec) {
  const bool dextar = spec.robot == "dextar";
  std::istringstream lines(text);
  std::vector<std::string> header;
  std::map<std::string, std::size_t> column =
      dextar ? plotColumns(lines, dir, {"tracker", "crossed", "max_joint_error_deg"}, header)
             : plotColumns(lines, dir, {"strategy", "preload", "status", "peak"}, header);
  for (const SweepParameter& p : spec.sweep.parameters)
    if (!column.count(p.key))
      throw UsageError("study plot: " + (dir / "cells.csv").string() + " has no column " + p.key);
  ui::SweepFigure figure;
  figure.title = dextar ? "Singularity crossing over the swept parameters: largest joint error"
                        : "Peak drive force over the swept parameters";
  figure.y_label = dextar ? "largest joint error (deg)" : "peak drive force (N)";
  figure.hollow_means = dextar ? "blocked" : "";
  for (const SweepParameter& p : spec.sweep.parameters) {
    figure.parameters.push_back(p.key + (p.unit == "1" ? "" : " (" + p.unit + ")"));
    figure.log.push_back(
        p.log && std::all_of(p.values.begin(), p.values.end(), [](double v) { return v > 0.0; }));
  }
  std::map<std::string, std::size_t> series;
  std::map<std::string, long> not_run;
  std::size_t cells = 0;
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = csvFields(line, header.size());
    if (f.size() < header.size()) continue;  // a row cut short: not a cell
    ++cells;
    std::string name = dextar ? f[column["tracker"]] : f[column["strategy"]];
    if (!dextar && name == "two-arm" && std::strtod(f[column["preload"]].c_str(), nullptr) != 0.0)
      name += " @ " + f[column["preload"]] + " N";
    if (!dextar && f[column["status"]] != "ok") {
      ++not_run[f[column["status"]]];
      continue;
    }
    const auto [at, added] = series.emplace(name, figure.series.size());
    if (added) figure.series.push_back(name);
    ui::SweepFigure::Cell c;
    for (const SweepParameter& p : spec.sweep.parameters)
      c.x.push_back(std::strtod(f[column[p.key]].c_str(), nullptr));
    c.y = std::strtod(f[column[dextar ? "max_joint_error_deg" : "peak"]].c_str(), nullptr);
    c.series = at->second;
    c.filled = !dextar || f[column["crossed"]] == "true";
    figure.cells.push_back(c);
  }
  figure.subtitle = std::to_string(cells) + " cells at " + std::to_string(spec.sweep.pointCount()) +
                    " sweep points";
  for (const auto& [status, count] : not_run)
    figure.subtitle += ", " + std::to_string(count) + " " + status + " (not drawn)";
  if (figure.cells.empty())
    throw UsageError("study plot: " + dir.string() + ": no cell of the sweep ran: nothing to draw");
  const fs::path out = prepareDir(out_dir, "--plots");
  OffscreenGui gui;
  writeStudyFigure(out / "sweep.png", [&](const fs::path& f) { ui::writeSweepFigure(f, figure); });
}

void runPlot(const PlotOptions& o) {
  const fs::path dir = o.dir;
  std::string text;
  StudySpec spec;
  try {  // a folder that is not a study's result is bad input, said as such (exit 2)
    text = config::readTextFile(dir / "cells.csv", "study result");
    spec = parseStudy(config::readTextFile(dir / "study.yaml", "study file"),
                      (dir / "study.yaml").string());
  } catch (const std::exception& e) {
    throw UsageError(std::string("study plot: ") + e.what());
  }
  // A sweep's cells differ by their point: maps of one goal grid or one crossing map would
  // draw several points' cells on one place.
  if (!spec.sweep.empty()) return drawSweepFigure(text, dir, o.out.empty() ? o.dir : o.out, spec);
  if (spec.robot == "dextar") return drawDextarMaps(text, dir, o.out.empty() ? o.dir : o.out, spec);
  WorkspaceCells figures;
  PeakSpreads spreads;
  readPlotCells(text, dir, spec, figures, spreads);
  if (figures.empty() && spreads.empty())
    throw UsageError(
        "study plot: " + dir.string() +
        ": nothing to draw: the workspace map needs goals from one start on a grid of at least "
        "2 x 2 (moves.grid or moves.random), the peaks' distribution an uncertainty with "
        "samples > 1; read cells.csv or cells.jsonl instead");
  const fs::path out = prepareDir(o.out.empty() ? o.dir : o.out, "--plots");
  OffscreenGui gui;
  drawPeakDistributions(out, spec, spreads);
  drawWorkspaceMaps(out, spec, figures);
}

}  // namespace
}  // namespace study_commands

void addStudyCommands(CLI::App& app) {
  using namespace study_commands;
  auto study = std::make_shared<StudyOptions>();
  auto merge = std::make_shared<MergeOptions>();
  CLI::App* s = app.add_subcommand(
      "study", "Run a study file's cells (ARCHI moves or DexTAR crossings) into --out");
  s->add_option("FILE", study->file, "Study file (YAML, format: nacelle-study)");
  s->add_option("--out", study->out,
                "Result folder: cells.csv, cells.jsonl, columns.json (each column's unit and "
                "type), summary.json (resumed if there)");
  s->add_option("--jobs", study->jobs, "Threads (0, the default: every core)")->default_val(0);
  s->add_option("--shard", study->shard, "Run only groups with index % N == I")->default_val("0/1");
  s->add_flag("--quiet", study->quiet, "Progress as one line per 10 %");
  s->add_option("--config", study->config,
                "Robot configuration file (default: resources/robots/<the study's robot>.yaml)");
  s->add_flag("--dry-run", study->dry_run,
              "Print the cell count and an estimate of the time on this machine (a few groups "
              "run to time them); write nothing");
  s->add_option("--reuse", study->reuse,
                "Result folder of an earlier version of this study (same robot configuration "
                "and build): its cells are taken, not run again (an --out holding one is "
                "reused without it)");
  CLI::App* m = s->add_subcommand("merge", "Join shards' result folders into OUT, checked");
  m->add_option("OUT", merge->out, "Merged result folder")->required();
  m->add_option("DIR", merge->dirs, "Shard result folders")->required();
  m->callback([merge] { runMerge(*merge); });
  auto plot = std::make_shared<PlotOptions>();
  CLI::App* p = s->add_subcommand(
      "plot",
      "Workspace maps (PNG) of an ARCHI study's results: min-inf and two-arm against min-2");
  p->add_option("DIR", plot->dir, "Result folder of a study (or of a merge)")->required();
  p->add_option("--plots", plot->out, "Where to write the PNGs (default: DIR)");
  p->callback([plot] { runPlot(*plot); });
  s->callback([study, m, p] {
    if (!m->parsed() && !p->parsed()) runStudy(*study);
  });
}

}  // namespace nacelle::sim
