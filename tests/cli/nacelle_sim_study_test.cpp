// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-sim study run as a user runs it: the same bytes whatever the threads, shards or
// interruptions, and bad study files refused with the key and line.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct SimRun {
  int exit_code = -1;
  std::string err;
};

/// A fresh folder of this test process.
std::string scratch(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("nacelle-study-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

std::string readFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const std::string& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

/// Starts nacelle-sim with `args`, stderr to `err_file`, stdout discarded.
pid_t spawnSim(const std::vector<std::string>& args, const std::string& err_file) {
  std::vector<std::string> all{NACELLE_SIM_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

int waitExit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

SimRun runSim(const std::vector<std::string>& args) {
  const std::string err_file = scratch("stderr.txt");
  SimRun run;
  const pid_t pid = spawnSim(args, err_file);
  EXPECT_GT(pid, 0);
  if (pid <= 0) return run;
  run.exit_code = waitExit(pid);
  run.err = readFile(err_file);
  return run;
}

/// A small study of short moves near the paper's start, `groups` move cases of 3 cells.
/// Where column `name` sits in a cells.csv header (its size if absent: a test then fails).
std::size_t columnOf(const std::vector<std::string>& header, const char* name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

std::string studyText(int grid_x, int grid_y, const std::string& extra = "") {
  return "format: nacelle-study\n"
         "version: 1\n"
         "robot: archi\n"
         "seed: 11\n"
         "moves:\n"
         "  start: [1.1, -0.6, 0]\n"
         "  grid:\n"
         "    x: {from: 1.05, to: 1.15, count: " +
         std::to_string(grid_x) +
         "}\n"
         "    y: {from: -0.62, to: -0.58, count: " +
         std::to_string(grid_y) +
         "}\n"
         "    theta: [0, 0.2]\n"
         "durations: [0.1]\n" +
         extra;
}

const std::string kUncertainty =
    "uncertainty:\n"
    "  samples: 2\n"
    "  mass: {distribution: uniform, spread: 0.1}\n"
    "  friction: {distribution: normal, spread: 0.1}\n";

std::string writeStudy(const std::string& name, const std::string& text) {
  const std::string file = scratch(name + ".yaml");
  writeFile(file, text);
  return file;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// Runs `study` into a new folder `name` with `args`; the folder.
std::string runInto(const std::string& study, const std::string& name,
                    std::vector<std::string> args = {}) {
  const std::string dir = scratch(name);
  std::vector<std::string> all{"study", study, "--out", dir, "--quiet"};
  all.insert(all.end(), args.begin(), args.end());
  const SimRun r = runSim(all);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir;
}

TEST(StudyCli, JobsOneAndTwoWriteTheSameBytes) {
  const std::string study = writeStudy("jobs", studyText(2, 2, kUncertainty));
  const std::string one = runInto(study, "one", {"--jobs", "1"});
  const std::string two = runInto(study, "two", {"--jobs", "2"});
  const std::string csv = readFile(one + "/cells.csv");
  EXPECT_EQ(csv, readFile(two + "/cells.csv"));
  EXPECT_EQ(readFile(one + "/summary.json"), readFile(two + "/summary.json"));

  // 2 × 2 × 2 goals × 2 plant draws = 16 cases of 3 strategies, in index order.
  const std::vector<std::string> rows = lines(csv);
  ASSERT_EQ(rows.size(), 1u + 48u);
  const std::vector<std::string> header = fields(rows[0]);
  const auto col = [&header](const char* name) { return columnOf(header, name); };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    ASSERT_EQ(f.size(), header.size()) << rows[i];
    EXPECT_EQ(f[0], std::to_string(i - 1));
    ASSERT_EQ(f[col("status")], "ok") << rows[i];
    const double peak = std::stod(f[col("peak")]), ratio = std::stod(f[col("peak_vs_min2")]);
    EXPECT_GT(peak, 1.0);
    EXPECT_NEAR(std::stod(f[col("margin")]), 750.0 - peak, 1e-3);
    if (f[col("strategy")] == "min-2") {
      EXPECT_EQ(f[col("peak_vs_min2")], "1.0000");
    }
    // min-inf minimises the largest force: a case where it needs more than min-2 is a bug.
    if (f[col("strategy")] == "min-inf") {
      EXPECT_LE(ratio, 1.0 + 1e-3) << rows[i];
    }
    // One plant draw per case, the same for its three strategies, and a draw, not 1.
    const std::string& first_of_case = rows[1 + 3 * ((i - 1) / 3)];
    EXPECT_EQ(f[col("mass_scale")], fields(first_of_case)[col("mass_scale")]);
    EXPECT_NE(f[col("mass_scale")], "1.000000");
  }
  // The same cells as JSON lines: one object a row, the header's keys, typed values.
  const std::string jsonl = readFile(one + "/cells.jsonl");
  EXPECT_EQ(jsonl, readFile(two + "/cells.jsonl"));
  const std::vector<std::string> objects = lines(jsonl);
  ASSERT_EQ(objects.size(), 48u);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto cell = nlohmann::json::parse(objects[i]);
    const std::vector<std::string> f = fields(rows[i + 1]);
    ASSERT_EQ(cell.size(), header.size());
    EXPECT_EQ(cell["cell"].get<int>(), static_cast<int>(i));
    EXPECT_EQ(cell["strategy"].get<std::string>(), f[col("strategy")]);
    EXPECT_NEAR(cell["peak"].get<double>(), std::stod(f[col("peak")]), 1e-9);
  }
  const auto summary = nlohmann::json::parse(readFile(one + "/summary.json"));
  EXPECT_EQ(summary["cells_present"], 48);
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["strategies"]["min-inf"]["cells_ok"], 16);
}

TEST(StudyCli, ThreeShardsMergedAreOneRunByteForByte) {
  const std::string study = writeStudy("shards", studyText(2, 2, kUncertainty));
  const std::string whole = runInto(study, "whole");
  std::vector<std::string> merge{"study", "merge", scratch("merged")};
  for (int i = 0; i < 3; ++i) {
    const std::string shard = "shard" + std::to_string(i);
    merge.push_back(runInto(study, shard, {"--shard", std::to_string(i) + "/3", "--jobs", "1"}));
    // A shard holds its share only.
    EXPECT_LT(lines(readFile(merge.back() + "/cells.csv")).size(), 49u);
  }
  const SimRun r = runSim(merge);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(merge[2] + "/cells.csv"), readFile(whole + "/cells.csv"));
  EXPECT_EQ(readFile(merge[2] + "/cells.jsonl"), readFile(whole + "/cells.jsonl"));
  EXPECT_EQ(readFile(merge[2] + "/summary.json"), readFile(whole + "/summary.json"));
}

TEST(StudyCli, MergeRefusesAnotherStudyAndNamesMissingCells) {
  const std::string study = writeStudy("a", studyText(1, 2));
  const std::string shard0 = runInto(study, "a0", {"--shard", "0/2"});
  const std::string shard1 = runInto(study, "a1", {"--shard", "1/2"});
  // Only shard 0: groups 1 and 3 (cells 3-5, 9-11) are missing, and named.
  SimRun r = runSim({"study", "merge", scratch("m1"), shard0});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("6 of 12 cells missing: 3, 4, 5, 9, 10, 11"), std::string::npos) << r.err;

  const std::string other_study = writeStudy("c", [] {
    std::string t = studyText(1, 2);
    t.replace(t.find("seed: 11"), 8, "seed: 12");
    return t;
  }());
  const std::string foreign = runInto(other_study, "c1", {"--shard", "1/2"});
  r = runSim({"study", "merge", scratch("m2"), shard0, foreign});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds another study"), std::string::npos) << r.err;
  // Nor does a run add another study's cells to a folder.
  r = runSim({"study", other_study, "--out", shard0, "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds the results of another study"), std::string::npos) << r.err;

  // Nor into rows that lost their study.json.
  fs::remove(fs::path(shard1) / "study.json");
  r = runSim({"study", study, "--out", shard1, "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no study.json"), std::string::npos) << r.err;
  r = runSim({"study", "merge", scratch("m3"), shard0, shard1});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a study result"), std::string::npos) << r.err;
}

/// Waits until `csv` holds at least `rows` complete rows after its header (or 20 s).
bool waitForRows(const std::string& csv, std::size_t rows) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until) {
    const std::string text = readFile(csv);
    if (static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) >= rows + 1)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

TEST(StudyCli, ASecondRunIntoAFolderInUseIsRefusedAndNoRowIsLost) {
  // 480 cases: most of a second on one thread, time for a second run to start beside it.
  const std::string study = writeStudy("busy", studyText(12, 20));
  const std::string reference = runInto(study, "busy-reference", {"--jobs", "2"});
  const std::string dir = scratch("busy");
  const pid_t first =
      spawnSim({"study", study, "--out", dir, "--jobs", "1", "--quiet"}, scratch("busy-1.txt"));
  ASSERT_GT(first, 0);
  ASSERT_TRUE(waitForRows(dir + "/cells.csv", 3));
  const SimRun second = runSim({"study", study, "--out", dir, "--quiet"});
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_NE(second.err.find("another nacelle-sim (pid " + std::to_string(first) + ")"),
            std::string::npos)
      << second.err;
  // The merge into it is refused as well.
  EXPECT_EQ(runSim({"study", "merge", dir, reference}).exit_code, 2);
  EXPECT_EQ(waitExit(first), 0);
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(reference + "/cells.csv")) << "every row";
  EXPECT_EQ(nlohmann::json::parse(readFile(dir + "/summary.json"))["complete"], true);
}

TEST(StudyCli, AKilledRunLeavesNoLockBehind) {
  const std::string study = writeStudy("killed-lock", studyText(12, 10));
  const std::string dir = scratch("killed-lock");
  const pid_t pid = spawnSim({"study", study, "--out", dir, "--jobs", "1", "--quiet"},
                             scratch("killed-lock.txt"));
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(waitForRows(dir + "/cells.csv", 3));
  ::kill(pid, SIGKILL);
  waitExit(pid);
  const SimRun again = runSim({"study", study, "--out", dir, "--quiet"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST(StudyCli, MergeNeverReplacesARunsOrAnotherStudysFolderAndItsResultPlots) {
  const std::string study = writeStudy("mg", studyText(3, 2));
  const std::string shard0 = runInto(study, "mg0", {"--shard", "0/2"});
  const std::string shard1 = runInto(study, "mg1", {"--shard", "1/2"});
  const std::string whole = runInto(study, "mg-whole");
  const std::string before = readFile(whole + "/cells.csv");
  // Into a run's folder of the same study: refused, the run's rows as they were.
  SimRun r = runSim({"study", "merge", whole, shard0, shard1});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds a run of this study, not a merge"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(whole + "/cells.csv"), before);
  // Into another study's folder: refused.
  std::string other_text = studyText(3, 2);
  other_text.replace(other_text.find("seed: 11"), 8, "seed: 13");
  const std::string other = runInto(writeStudy("mg-other", other_text), "mg-other");
  r = runSim({"study", "merge", other, shard0, shard1});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds another study's results"), std::string::npos) << r.err;
  // Into a new folder, and again into that merge: fine; and the merge plots.
  const std::string merged = scratch("mg-merged");
  ASSERT_EQ(runSim({"study", "merge", merged, shard0, shard1}).exit_code, 0);
  r = runSim({"study", "merge", merged, shard0, shard1});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(merged + "/cells.csv"), before);
  r = runSim({"study", "plot", merged, "--plots", scratch("mg-figures")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // A run into a merge's folder is not a resume.
  r = runSim({"study", study, "--out", merged, "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds a merge of shards"), std::string::npos) << r.err;
}

TEST(StudyCli, InterruptedRunStopsAfterItsCellsInFlightAndResumesToTheSameResult) {
  // 12 × 10 × 2 = 240 cases: long enough (about a second) to be interrupted.
  const std::string study = writeStudy("long", studyText(12, 10));
  const std::string reference = runInto(study, "reference", {"--jobs", "2"});
  const std::string dir = scratch("interrupted");
  const pid_t pid = spawnSim({"study", study, "--out", dir, "--jobs", "2", "--quiet"},
                             scratch("interrupted-stderr.txt"));
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(waitForRows(dir + "/cells.csv", 6));
  ::kill(pid, SIGINT);
  EXPECT_EQ(waitExit(pid), 130);
  // Whole cases only, sorted, and fewer than all of them.
  const std::vector<std::string> rows = lines(readFile(dir + "/cells.csv"));
  ASSERT_GT(rows.size(), 1u);
  EXPECT_LT(rows.size(), 1u + 720u);
  EXPECT_EQ((rows.size() - 1) % 3, 0u);
  for (std::size_t i = 2; i < rows.size(); ++i)
    EXPECT_LT(std::stoul(fields(rows[i - 1])[0]), std::stoul(fields(rows[i])[0]));
  const auto partial = nlohmann::json::parse(readFile(dir + "/summary.json"));
  EXPECT_EQ(partial["complete"], false);

  const SimRun r = runSim({"study", study, "--out", dir, "--jobs", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("resuming"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(reference + "/cells.csv"));
  EXPECT_EQ(readFile(dir + "/summary.json"), readFile(reference + "/summary.json"));
}

TEST(StudyCli, KilledRunAndACutLastRowAreRedone) {
  const std::string study = writeStudy("killed", studyText(12, 10));
  const std::string reference = runInto(study, "reference");
  const std::string dir = scratch("killed");
  const pid_t pid =
      spawnSim({"study", study, "--out", dir, "--quiet"}, scratch("killed-stderr.txt"));
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(waitForRows(dir + "/cells.csv", 3));
  ::kill(pid, SIGKILL);
  waitExit(pid);
  // As a kill in the middle of a write leaves it: the last row cut short, its case incomplete.
  std::string text = readFile(dir + "/cells.csv");
  ASSERT_LT(lines(text).size(), 1u + 720u);
  const std::size_t last = text.rfind('\n', text.size() - 2);
  text.resize(last + 1 + (text.size() - last) / 2);
  writeFile(dir + "/cells.csv", text);

  const SimRun r = runSim({"study", study, "--out", dir, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(reference + "/cells.csv"));
  // And a finished study run again runs nothing and changes nothing.
  const SimRun again = runSim({"study", study, "--out", dir});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 cells run"), std::string::npos) << again.err;
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(reference + "/cells.csv"));
}

TEST(StudyCli, RandomGoalsAreReachableAndTheSeedsOwn) {
  const std::string random =
      "format: nacelle-study\nversion: 1\nrobot: archi\nseed: SEED\nmoves:\n"
      "  start: [1.1, -0.6, 0]\n"
      "  random: {count: 6, x: [0.6, 1.8], y: [-0.9, -0.2], theta: [-0.3, 0.3]}\n"
      "durations: [0.5]\nstrategies: [min-2]\n";
  const auto withSeed = [&](const char* seed) {
    std::string t = random;
    t.replace(t.find("SEED"), 4, seed);
    return t;
  };
  const std::string a = readFile(runInto(writeStudy("r1", withSeed("1")), "r1") + "/cells.csv");
  const std::string again =
      readFile(runInto(writeStudy("r1b", withSeed("1")), "r1b", {"--jobs", "1"}) + "/cells.csv");
  const std::string b = readFile(runInto(writeStudy("r2", withSeed("2")), "r2") + "/cells.csv");
  EXPECT_EQ(a, again);
  EXPECT_NE(a, b);
  const std::vector<std::string> rows = lines(a);
  ASSERT_EQ(rows.size(), 7u);
  // The box reaches far outside the workspace; the goals drawn in it do not.
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(rows[i].find(",unreachable,"), std::string::npos) << rows[i];
}

TEST(StudyCli, UnreachableAndRefusedMovesAreCellsWithAStatus) {
  // x = 1.7 m, y = -0.05 m puts the arms flat on the rails; a 1 ms move needs kilonewtons.
  std::string text = studyText(1, 1);
  text.replace(text.find("x: {from: 1.05, to: 1.15, count: 1}"), 35,
               "x: {from: 1.1, to: 1.7, count: 2}");
  text.replace(text.find("y: {from: -0.62, to: -0.58, count: 1}"), 37,
               "y: {from: -0.62, to: -0.05, count: 2}");
  text.replace(text.find("durations: [0.1]"), 16, "durations: [0.1, 0.001]");
  const std::string dir = runInto(writeStudy("unreachable", text), "unreachable");
  const std::string csv = readFile(dir + "/cells.csv");
  EXPECT_NE(csv.find(",unreachable,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",over-force,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",ok,"), std::string::npos) << csv;
  const auto summary = nlohmann::json::parse(readFile(dir + "/summary.json"));
  EXPECT_EQ(summary["complete"], true);
}

// The workspace map: a PNG per duration and profile, from a result folder (a merge's too).
TEST(StudyCli, PlotDrawsTheWorkspaceMapOfAResultFolder) {
  const std::string dir = runInto(writeStudy("plot", studyText(3, 2)), "plot");
  // Its columns' units beside its rows: an ARCHI study's forces in N, its errors in mm.
  const auto schema = nlohmann::json::parse(readFile(dir + "/columns.json"));
  std::map<std::string, std::string> units;
  for (const auto& c : schema["columns"]) units[c["name"]] = c["unit"];
  EXPECT_EQ(units["peak"], "N");
  EXPECT_EQ(units["duration"], "s");
  EXPECT_EQ(units["max_error_xy_mm"], "mm");
  const std::string figures = scratch("plot-figures");
  SimRun r = runSim({"study", "plot", dir, "--plots", figures});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<fs::path> pngs;
  for (const auto& entry : fs::directory_iterator(figures))
    if (entry.path().extension() == ".png") pngs.push_back(entry.path());
  ASSERT_EQ(pngs.size(), 2u) << "one per goal θ (0 and 0.2)";
  const std::string png = readFile(pngs[0].string());
  ASSERT_GT(png.size(), 10000u) << "a drawn figure, not an empty one";
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // And the same figure as SVG beside it, for a paper: vector text, the figure's own words.
  fs::path svg = pngs[0];
  svg.replace_extension(".svg");
  const std::string vector = readFile(svg.string());
  ASSERT_GT(vector.size(), 10000u) << svg;
  EXPECT_EQ(vector.rfind("<?xml", 0), 0u);
  EXPECT_NE(vector.find("<svg"), std::string::npos);
  EXPECT_NE(vector.find("min-2"), std::string::npos) << "its labels are text, not pixels";
  // Not a study result, or a DexTAR one: refused, saying why.
  r = runSim({"study", "plot", scratch("nothing")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cells.csv"), std::string::npos) << r.err;
}

// The summary per group: each move's (its goal's), duration's and profile's peaks over the
// draws, by strategy, not pooled with another goal's.
TEST(StudyCli, TheSummaryGivesEachGroupsQuantilesNotThePooledOnes) {
  const std::string dir = runInto(
      writeStudy("groups", studyText(2, 1, kUncertainty + "strategies: [min-2, min-inf]\n")),
      "groups");
  const std::vector<std::string> rows = lines(readFile(dir + "/cells.csv"));
  const std::vector<std::string> header = fields(rows[0]);
  const auto col = [&header](const char* name) { return columnOf(header, name); };
  std::map<std::pair<int, std::string>, std::vector<double>> peaks;  // (move, strategy)
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    if (f[col("status")] == "ok")
      peaks[{std::stoi(f[col("move")]), f[col("strategy")]}].push_back(std::stod(f[col("peak")]));
  }
  const auto summary = nlohmann::json::parse(readFile(dir + "/summary.json"));
  const auto& groups = summary["by_group"];
  ASSERT_EQ(groups.size(), 4u) << "2 goals × 2 orientations, one duration and profile";
  for (const auto& g : groups) {
    const int move = g["move"].get<int>();
    EXPECT_EQ(g["goal"].size(), 3u);
    EXPECT_DOUBLE_EQ(g["duration"].get<double>(), 0.1);
    for (const std::string strategy : {"min-2", "min-inf"}) {
      std::vector<double> v = peaks[{move, strategy}];
      ASSERT_EQ(v.size(), 2u) << "two draws a case";
      std::sort(v.begin(), v.end());
      const auto& q = g["strategies"][strategy]["peak_force"];
      EXPECT_NEAR(q["min"].get<double>(), v.front(), 1e-4);
      EXPECT_NEAR(q["max"].get<double>(), v.back(), 1e-4);
      EXPECT_NEAR(q["median"].get<double>(), 0.5 * (v[0] + v[1]), 1e-4) << "interpolated";
      EXPECT_NEAR(q["p25"].get<double>(), v[0] + 0.25 * (v[1] - v[0]), 1e-4);
    }
  }
}

// The peaks' figure draws two-arm once per preload: a preload's peaks are not another's.
TEST(StudyCli, ThePeaksFigureDrawsEachPreloadApart) {
  const std::string dir = runInto(
      writeStudy(
          "preloads",
          studyText(1, 1, kUncertainty + "strategies: [two-arm, min-2]\npreload: [0, 50]\n")),
      "preloads");
  const SimRun plot = runSim({"study", "plot", dir});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  // One goal at each of two orientations: more than one move, so one figure each.
  const std::string svg = readFile(dir + "/peaks-0.100s-sine-ramp-move0.svg");
  ASSERT_FALSE(svg.empty());
  EXPECT_NE(svg.find("two-arm @ 50 N"), std::string::npos) << "the preloaded two-arm, apart";
  EXPECT_NE(svg.find("min-2"), std::string::npos);
}

// The README's Python example: the standard library alone reads cells.jsonl, prints each
// group's quantiles and draws the figure; its medians are the rows' own.
TEST(StudyCli, ThePythonExampleReadsTheCellsAndDrawsTheirFigure) {
  const std::string dir = runInto(
      writeStudy("python", studyText(2, 2, kUncertainty + "strategies: [min-2, min-inf]\n")),
      "python");
  const std::string svg = scratch("python-figure.svg"), out = scratch("python-out.txt");
  const std::string command = std::string("python3 ") + NACELLE_SOURCE_DIR +
                              "/resources/studies/peaks_by_strategy.py '" + dir + "' '" + svg +
                              "' > '" + out + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << readFile(out);
  // The medians of cells.csv's peaks, by strategy (one duration, one profile here).
  const std::vector<std::string> rows = lines(readFile(dir + "/cells.csv"));
  const std::vector<std::string> header = fields(rows[0]);
  const auto col = [&header](const char* name) { return columnOf(header, name); };
  std::map<std::string, std::vector<double>> peaks;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    if (f[col("status")] == "ok") peaks[f[col("strategy")]].push_back(std::stod(f[col("peak")]));
  }
  ASSERT_EQ(peaks.size(), 2u);
  const std::vector<std::string> printed = lines(readFile(out));
  ASSERT_EQ(printed.size(), 3u) << readFile(out);
  EXPECT_EQ(printed[0], "duration_s,profile,strategy,cells,min_N,p25_N,median_N,p75_N,max_N");
  for (std::size_t k = 1; k < printed.size(); ++k) {
    const std::vector<std::string> f = fields(printed[k]);
    ASSERT_EQ(f.size(), 9u) << printed[k];
    std::vector<double>& v = peaks[f[2]];
    ASSERT_EQ(std::stoul(f[3]), v.size()) << printed[k];
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    EXPECT_NEAR(std::stod(f[6]), median, 1e-3) << printed[k];
    EXPECT_NEAR(std::stod(f[4]), v.front(), 1e-3);
    EXPECT_NEAR(std::stod(f[8]), v.back(), 1e-3);
  }
  EXPECT_EQ(fields(printed[1])[2], "min-2") << "the paper's order";
  const std::string figure = readFile(svg);
  EXPECT_EQ(figure.rfind("<svg", 0), 0u);
  EXPECT_NE(figure.find("min-inf, 0.1 s sine-ramp"), std::string::npos) << figure;
  // Not a result folder: said, exit 2.
  EXPECT_NE(
      std::system((std::string("python3 ") + NACELLE_SOURCE_DIR +
                   "/resources/studies/peaks_by_strategy.py /nonexistent " + svg + " 2>/dev/null")
                      .c_str()),
      0);
}

const std::string kDextar =
    "format: nacelle-study\n"
    "version: 1\n"
    "robot: dextar\n"
    "durations: [0.6, 0.8]\n"
    "eta: {magnitudes: [0, 2], signs: [1, -1]}\n"
    "trackers: [coasting, velocity]\n";

TEST(StudyCli, DextarCrossingsAreTheSameWhateverJobsAndShards) {
  const std::string study = writeStudy("dextar", kDextar);
  const std::string one = runInto(study, "d1", {"--jobs", "1"});
  const std::string two = runInto(study, "d2", {"--jobs", "2"});
  const std::string csv = readFile(one + "/cells.csv");
  EXPECT_EQ(csv, readFile(two + "/cells.csv"));
  const std::string s0 = runInto(study, "ds0", {"--shard", "0/2"});
  const std::string s1 = runInto(study, "ds1", {"--shard", "1/2"});
  const std::string merged = scratch("dm");
  const SimRun r = runSim({"study", "merge", merged, s1, s0});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(merged + "/cells.csv"), csv);
  EXPECT_EQ(readFile(merged + "/summary.json"), readFile(one + "/summary.json"));

  const std::vector<std::string> rows = lines(csv);
  ASSERT_EQ(rows.size(), 1u + 16u);
  const std::vector<std::string> header = fields(rows[0]);
  const auto col = [&header](const char* name) { return columnOf(header, name); };
  // The paper's crossing (0.8 s) with η cancelled and nacelle-rt's tracker crosses and returns;
  // at 0.6 s the turn at Pf asks more than the motors have and it never does (README).
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    ASSERT_EQ(f.size(), header.size()) << rows[i];
    if (f[col("duration")] == "0.600000") {
      EXPECT_EQ(f[col("crossed")], "false") << rows[i];
    }
    if (f[col("duration")] == "0.800000" && f[col("magnitude")] == "0.000000" &&
        f[col("tracker")] == "coasting") {
      EXPECT_EQ(f[col("crossed")], "true") << rows[i];
    }
    EXPECT_EQ(f[col("eta1")].front() == '-',
              f[col("sign")] == "1" && f[col("magnitude")] != "0.000000")
        << rows[i];
    EXPECT_TRUE(f[col("plant_healthy")] == "true" || f[col("plant_healthy")] == "false");
  }
  // JSON lines: the booleans as booleans; columns.json: every column's unit and type, in the
  // header's order, the same in the merge.
  const auto first = nlohmann::json::parse(lines(readFile(one + "/cells.jsonl")).front());
  EXPECT_TRUE(first["crossed"].is_boolean());
  const auto schema = nlohmann::json::parse(readFile(one + "/columns.json"));
  ASSERT_EQ(schema["columns"].size(), header.size());
  for (std::size_t i = 0; i < header.size(); ++i)
    EXPECT_EQ(schema["columns"][i]["name"], header[i]);
  EXPECT_EQ(schema["columns"][col("crossing_speed")]["unit"], "m/s");
  EXPECT_EQ(schema["columns"][col("crossed")]["type"], "boolean");
  EXPECT_EQ(schema["columns"][col("max_joint_error_deg")]["unit"], "deg");
  EXPECT_EQ(readFile(merged + "/columns.json"), readFile(one + "/columns.json"));
  // Its figure: the crossing map per tracker, crossed or not over speed and |η|, PNG and SVG;
  // the merged folder's the same.
  const std::string figures = scratch("d-figures");
  const SimRun plot = runSim({"study", "plot", merged, "--plots", figures});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  for (const char* tracker : {"coasting", "velocity"}) {
    const std::string png = readFile(figures + "/crossing-" + tracker + ".png");
    ASSERT_GT(png.size(), 10000u) << tracker;
    EXPECT_EQ(png.substr(1, 3), "PNG");
    const std::string svg = readFile(figures + "/crossing-" + tracker + ".svg");
    EXPECT_NE(svg.find(std::string(tracker) + " tracker"), std::string::npos) << "its subtitle";
    // A ✗ for each of its cells that did not cross, as cells.csv says.
    long failed = 0, marks = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const std::vector<std::string> f = fields(rows[i]);
      failed += f[col("tracker")] == tracker && f[col("crossed")] == "false" ? 1 : 0;
    }
    for (std::size_t at = svg.find("✗"); at != std::string::npos; at = svg.find("✗", at + 1))
      ++marks;
    EXPECT_GT(failed, 0) << "the 0.6 s crossings fail";
    EXPECT_EQ(marks, failed + 1) << tracker << ": and the heading's (\"red ✗: did not cross\")";
  }
  // A DexTAR folder is not an ARCHI study's.
  const SimRun archi =
      runSim({"study", writeStudy("archi", studyText(1, 1)), "--out", one, "--quiet"});
  EXPECT_EQ(archi.exit_code, 2);
}

// Pairs of poses, each move from its own start, on robots whose nacelle inertia and encoder
// offsets are drawn per case.
TEST(StudyCli, PairsOfPosesRunFromTheirOwnStartsWithInertiaAndOffsetDraws) {
  const std::string text =
      "format: nacelle-study\nversion: 1\nrobot: archi\nseed: 5\nmoves:\n  pairs:\n"
      "    - [[1.1, -0.6, 0], [1.15, -0.62, 0.2]]\n"
      "    - [[1.15, -0.62, 0.2], [1.1, -0.6, 0]]\n"
      "durations: [0.3]\n"
      "uncertainty:\n  samples: 2\n  inertia: {distribution: uniform, spread: 0.2}\n"
      "  offsets: {distribution: normal, spread: 0.0005}\n";
  const std::string dir = runInto(writeStudy("pairs", text), "pairs");
  const std::vector<std::string> rows = lines(readFile(dir + "/cells.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 3);  // 2 pairs × 2 draws × 3 strategies
  const std::vector<std::string> header = fields(rows[0]);
  const auto col = [&header](const char* name) { return columnOf(header, name); };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields(rows[i]);
    ASSERT_EQ(f[col("status")], "ok") << rows[i];
    const bool second = f[col("move")] == "1";
    EXPECT_EQ(f[col("start_x")], second ? "1.150000" : "1.100000") << rows[i];
    EXPECT_EQ(f[col("goal_x")], second ? "1.100000" : "1.150000") << rows[i];
    EXPECT_EQ(f[col("mass_scale")], "1.000000") << "not drawn";
    EXPECT_NE(f[col("inertia_scale")], "1.000000");
    // The configuration's own sensor offset (20 um on drive 1) plus the draw.
    EXPECT_NE(f[col("offset_mm_1")], "0.0200");
    const std::vector<std::string> first = fields(rows[1 + 3 * ((i - 1) / 3)]);
    EXPECT_EQ(f[col("offset_mm_3")], first[col("offset_mm_3")]) << "one draw a case";
  }
  // The plot: no workspace map (goals from one start only), the peaks over the draws.
  const SimRun plot = runSim({"study", "plot", dir});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().rfind("workspace-", 0), std::string::npos)
        << entry.path();
  // One figure a move (two moves here): one move's peaks are not pooled with the other's.
  for (const char* move : {"0", "1"}) {
    const std::string name = dir + "/peaks-0.300s-sine-ramp-move" + move;
    const std::string png = readFile(name + ".png");
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_EQ(readFile(name + ".svg").rfind("<?xml", 0), 0u);
    EXPECT_NE(readFile(name + ".svg").find("move " + std::string(move)), std::string::npos)
        << "its subtitle names its move";
  }
  EXPECT_FALSE(fs::exists(dir + "/peaks-0.300s-sine-ramp.png")) << "no pooled figure";
  // Without draws there is nothing to draw: said, exit 2.
  const std::string plain =
      runInto(writeStudy("pairs-plain", text.substr(0, text.find("uncertainty:"))), "pairs-plain");
  const SimRun none = runSim({"study", "plot", plain});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("nothing to draw"), std::string::npos) << none.err;
}

TEST(StudyCli, BadStudyFilesAreRefusedWithTheKeyAndLine) {
  struct Case {
    std::string from, to, words;
  };
  const std::string good = studyText(1, 1);
  const Case cases[] = {
      {"format: nacelle-study", "format: nacelle-program", ":1: format: must be nacelle-study"},
      {"version: 1", "version: 2", ":2: version: version 2 is not supported"},
      {"robot: archi", "robot: scara", ":3: robot: unknown robot 'scara'"},
      {"seed: 11", "seed: 1.5", ":4: seed: must be a whole number"},
      {"  start: [1.1, -0.6, 0]", "  start: [1.1, -0.6]", ":6: moves.start: must be [x, y, theta]"},
      {"count: 1}\n    y", "count: 0}\n    y", ":8: moves.grid.x.count: must be a whole number"},
      {"to: -0.58", "to: abc", ":9: moves.grid.y.to: expected a number, got 'abc'"},
      {"theta: [0, 0.2]", "theta: [0, .nan]", ":10: moves.grid.theta[1]: expected a finite number"},
      {"durations: [0.1]", "durations: [0.1, 0]", ":11: durations[1]: expected 0.001 to 60 s"},
      // Units nobody would mean: milliseconds for seconds, degrees for radians.
      {"durations: [0.1]", "durations: [400]", ":11: durations[0]: expected 0.001 to 60 s"},
      {"theta: [0, 0.2]", "theta: [0, 90]", ":10: moves.grid.theta[1]: expected -6.28"},
      {"  start: [1.1, -0.6, 0]", "  start: [1.1, -0.6, 90]", ":6: moves.start[2]: expected -6.28"},
      {"durations: [0.1]", "durations: [0.1]\nprofiles: [zigzag]",
       ":12: profiles[0]: unknown profile 'zigzag'"},
      {"durations: [0.1]", "durations: [0.1]\nstrategies: [min-2, min-2]",
       ":12: strategies[1]: given twice"},
      {"durations: [0.1]", "durations: [0.1]\npreload: [0, 900]",
       ":12: preload[1]: expected -750 to 750 N"},
      {"durations: [0.1]", "durations: [0.1]\ncolour: red", ":12: unknown key 'colour'"},
      {"durations: [0.1]",
       "durations: [0.1]\nuncertainty:\n  samples: 2\n  mass: {distribution: cauchy, spread: 0.1}",
       ":14: uncertainty.mass.distribution: unknown distribution 'cauchy'"},
      {"durations: [0.1]", "durations: [0.1]\nuncertainty:\n  samples: 2",
       ":13: uncertainty: draws nothing"},
      {"  grid:", "  random: {count: 2, x: [1, 1.2], y: [-0.7, -0.5], theta: [0, 0]}\n  grid:",
       ":6: moves: needs exactly one of grid"},
      {"durations: [0.1]", "durations: [0.1]\nseed: 3", ":12: seed: given twice (first at line 4)"},
      {"  grid:", "  pairs: [[[1, -0.6, 0], [1.1, -0.6, 0]]]\n  grid:",
       ":6: moves: needs exactly one of grid"},
      {"durations: [0.1]",
       "durations: [0.1]\nuncertainty:\n  samples: 2\n  offsets: {distribution: uniform, spread: "
       "0.01}",
       ":14: uncertainty.offsets.spread: expected 0 to 0.005"},
  };
  const Case dextar_cases[] = {
      {"durations: [0.6, 0.8]", "durations: [0.3]", ":4: durations[0]: expected 0.4 to 20 s"},
      {"signs: [1, -1]", "signs: [1, 0]", ":5: eta.signs: each sign must be 1 or -1"},
      {"magnitudes: [0, 2]", "magnitudes: [0, 9]", ":5: eta.magnitudes[1]: expected 0 to 8"},
      {"trackers: [coasting, velocity]", "trackers: [psychic]",
       ":6: trackers[0]: expected coasting or velocity"},
      {"trackers: [coasting, velocity]", "moves: {}", ":6: unknown key 'moves'"},
      {"trackers: [coasting, velocity]", "loop: rigid\nstiffness_scales: [1, 2]",
       ":7: stiffness_scales: the loop is rigid"},
  };
  std::vector<std::pair<std::string, Case>> all;
  for (const Case& c : cases) all.emplace_back(good, c);
  for (const Case& c : dextar_cases) all.emplace_back(kDextar, c);
  for (const auto& [base, c] : all) {
    std::string text = base;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const std::string file = writeStudy("bad", text);
    const std::string dir = scratch("bad-out");
    const SimRun r = runSim({"study", file, "--out", dir});
    EXPECT_EQ(r.exit_code, 2) << c.to;
    EXPECT_NE(r.err.find(file + c.words), std::string::npos) << c.to << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << "a refused study must leave no result folder";
  }
  const SimRun shard =
      runSim({"study", writeStudy("ok", good), "--out", scratch("x"), "--shard", "3/3"});
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard"), std::string::npos) << shard.err;
}

/// The paper's move, min-2 and min-inf, swept over `sweep` (the sweep: section's lines).
std::string sweptStudy(const std::string& sweep) {
  return "format: nacelle-study\n"
         "version: 1\n"
         "robot: archi\n"
         "moves:\n"
         "  pairs: [[[0.95, -0.5, 1.5707963267948966], [1.35, -0.65, 0]]]\n"
         "durations: [0.4]\n"
         "strategies: [min-2, min-inf]\n"
         "sweep:\n" +
         sweep;
}

/// A cells.csv as rows of fields by column name.
std::vector<std::map<std::string, std::string>> cellsOf(const std::string& dir) {
  const std::vector<std::string> all = lines(readFile(dir + "/cells.csv"));
  std::vector<std::map<std::string, std::string>> out;
  if (all.empty()) return out;
  const std::vector<std::string> header = fields(all[0]);
  for (std::size_t i = 1; i < all.size(); ++i) {
    const std::vector<std::string> f = fields(all[i]);
    EXPECT_EQ(f.size(), header.size()) << all[i];
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) row[header[k]] = f[k];
    out.push_back(row);
  }
  return out;
}

TEST(StudyCli, ASweepRunsEveryCellAtEveryPointOfAnyConfigurationKey) {
  // The controller's gain in a list, the plant's own carriages (a key the shipped file lacks)
  // on a log-spaced grid, the sine-ramp's acceleration share: 2 × 3 × 2 points of 2 cells.
  const std::string study =
      writeStudy("sweep", sweptStudy("  parameters:\n"
                                     "    control.natural_frequency: {values: [15, 30], unit: Hz}\n"
                                     "    simulation.plant.masses.carriage_mass:\n"
                                     "      {from: 3, to: 6, count: 3, spacing: log, unit: kg}\n"
                                     "    accel_fraction: {values: [0.2, 0.3]}\n"));
  const std::string dir = runInto(study, "sweep");
  const auto cells = cellsOf(dir);
  ASSERT_EQ(cells.size(), 24u);
  const std::vector<std::string> header = fields(lines(readFile(dir + "/cells.csv"))[0]);
  const std::vector<std::string> last(header.end() - 3, header.end());
  EXPECT_EQ(last,
            (std::vector<std::string>{"control.natural_frequency",
                                      "simulation.plant.masses.carriage_mass", "accel_fraction"}));
  // The values as the design made them (the log grid's middle is √18 kg), the first parameter
  // outermost; every point's cells ran (this move is within reach at every point).
  std::set<std::string> masses;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    EXPECT_EQ(c.at("control.natural_frequency"), i < 12 ? "15" : "30");
    masses.insert(c.at("simulation.plant.masses.carriage_mass"));
    EXPECT_EQ(c.at("accel_fraction"), (i / 2) % 2 == 0 ? "0.2" : "0.3");
    ASSERT_EQ(c.at("status"), "ok") << i;
  }
  ASSERT_EQ(masses.size(), 3u);
  EXPECT_EQ(*masses.begin(), "3");
  EXPECT_NEAR(std::stod(*std::next(masses.begin())), std::sqrt(18.0), 1e-12);
  EXPECT_EQ(*masses.rbegin(), "6");
  // The physics, not the label: heavier true carriages need more force for the same move
  // under the same gains, strategy and profile; a faster ramp more than a slower one.
  const auto peak = [&](std::size_t i) { return std::stod(cells[i].at("peak")); };
  // Cell 4m (+ 12 at 30 Hz) is min-2 at the m-th mass and an acceleration share of 0.2.
  for (const std::size_t gains : {0u, 12u})
    for (const std::size_t mass : {0u, 1u})
      EXPECT_GT(peak(gains + 4 * mass + 4), peak(gains + 4 * mass) + 10.0)
          << "cell " << gains + 4 * mass;
  EXPECT_GT(peak(0), peak(2)) << "accelerating in a fifth of the move needs more than in 0.3";
  // columns.json gives the swept columns their units and roles.
  const auto columns = nlohmann::json::parse(readFile(dir + "/columns.json"))["columns"];
  EXPECT_EQ(columns[columns.size() - 3]["unit"], "Hz");
  EXPECT_EQ(columns[columns.size() - 2]["unit"], "kg");
  EXPECT_EQ(columns[columns.size() - 2]["role"], "input");
  // The summary keeps the points apart.
  const auto summary = nlohmann::json::parse(readFile(dir + "/summary.json"));
  ASSERT_EQ(summary["by_group"].size(), 12u);
  EXPECT_EQ(summary["by_group"][11]["sweep"]["control.natural_frequency"], 30.0);
  EXPECT_EQ(summary["by_group"][11]["sweep"]["accel_fraction"], 0.3);
}

TEST(StudyCli, DesignsDrawTheirPointsFromTheirSeedAndADryRunWritesNothing) {
  const auto design = [](const char* kind, int seed) {
    return sweptStudy(std::string("  design: ") + kind +
                      "\n  points: 16\n  seed: " + std::to_string(seed) +
                      "\n  parameters:\n"
                      "    control.natural_frequency: {from: 10, to: 40, unit: Hz}\n"
                      "    simulation.plant.masses.nacelle_mass:\n"
                      "      {from: 1, to: 4, spacing: log, unit: kg}\n");
  };
  for (const char* kind : {"latin-hypercube", "sobol"}) {
    const std::string a = runInto(writeStudy("d-a", design(kind, 5)), "design-a");
    const std::string b = runInto(writeStudy("d-b", design(kind, 5)), "design-b");
    const std::string c = runInto(writeStudy("d-c", design(kind, 6)), "design-c");
    EXPECT_EQ(readFile(a + "/cells.csv"), readFile(b + "/cells.csv")) << kind;
    EXPECT_NE(readFile(a + "/cells.csv"), readFile(c + "/cells.csv")) << kind;
    const auto cells = cellsOf(a);
    ASSERT_EQ(cells.size(), 32u) << kind;
    // 16 points: one in each sixteenth of each range (the Latin hypercube's promise, and
    // Sobol's for 2^4 points).
    std::set<long> frequency_strata, mass_strata;
    for (std::size_t i = 0; i < cells.size(); i += 2) {
      const double f = std::stod(cells[i].at("control.natural_frequency"));
      const double m = std::stod(cells[i].at("simulation.plant.masses.nacelle_mass"));
      frequency_strata.insert(static_cast<long>(std::floor((f - 10.0) / 30.0 * 16)));
      mass_strata.insert(static_cast<long>(std::floor(std::log(m) / std::log(4.0) * 16)));
    }
    EXPECT_EQ(frequency_strata.size(), 16u) << kind;
    EXPECT_EQ(mass_strata.size(), 16u) << kind;
  }
  // --dry-run: the cell count and an estimate, before anything runs; no folder.
  const std::string out = scratch("dry");
  const SimRun r =
      runSim({"study", writeStudy("dry", design("sobol", 5)), "--out", out, "--dry-run"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(StudyCli, ADryRunPrintsTheCellCountAndATimeEstimate) {
  const std::string study = writeStudy("dry2", studyText(2, 2, kUncertainty));
  const std::string out = scratch("dry2-out");
  const std::string printed = scratch("dry2.txt");
  ASSERT_EQ(std::system((std::string(NACELLE_SIM_PATH) + " study " + study + " --out " + out +
                         " --dry-run > " + printed + " 2>&1")
                            .c_str()),
            0)
      << readFile(printed);
  const std::string text = readFile(printed);
  EXPECT_NE(text.find("study: 48 cells in 16 groups of 3"), std::string::npos) << text;
  EXPECT_NE(text.find("study: about "), std::string::npos) << text;
  EXPECT_NE(text.find("nothing written"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
}

TEST(StudyCli, ASweepOutsideWhatTheConfigurationAllowsIsRefusedNamingItsKeyAndLine) {
  struct Case {
    std::string parameter, words;
  };
  const Case cases[] = {
      {"control.natural_frequncy: {values: [15], unit: Hz}",
       ":10: sweep.parameters.control.natural_frequncy: is not a number the"},
      {"control.natural_frequency: {values: [15, 200], unit: Hz}",
       ":10: sweep.parameters.control.natural_frequency: expected 5 to 60 Hz, got 200 (sweep "
       "point 2 of 2)"},
      {"control.natural_frequency: {values: [15], unit: rad/s}", "expected unit 'Hz'"},
      {"control.natural_frequency: {values: [15]}",
       ":10: sweep.parameters.control.natural_"
       "frequency: needs its unit"},
      {"masses.carriage_mass: {from: 0, to: 3, count: 3, spacing: log, unit: kg}",
       "spacing: log needs from and to above 0"},
      {"masses.carriage_mass: {from: 1, to: 3, unit: kg}", "count: missing"},
      {"geometry.working_side: {values: [1], unit: \"1\"}", "is a sign"},
      {"accel_fraction: {values: [0.7]}", "accel_fraction must be in (0, 0.5], got 0.7"},
      {"accel_fraction: {values: [0.001]}", "accelerates in less than a control period"},
      {"Control: {values: [1], unit: Hz}", "is not a key of the robot configuration"},
  };
  for (const Case& c : cases) {
    const std::string file =
        writeStudy("bad-sweep", sweptStudy("  parameters:\n    " + c.parameter + "\n"));
    const std::string dir = scratch("bad-sweep-out");
    const SimRun r = runSim({"study", file, "--out", dir});
    EXPECT_EQ(r.exit_code, 2) << c.parameter;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.parameter << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << "a refused study must leave no result folder";
  }
  // An element beyond the list, in block style (a flow map cannot hold "[").
  const std::string file =
      writeStudy("bad-index", sweptStudy("  parameters:\n    simulation.drive_offsets[5]:\n"
                                         "      values: [0.001]\n      unit: m\n"));
  const SimRun r = runSim({"study", file, "--dry-run"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has 4 elements (index 1 to 4)"), std::string::npos) << r.err;
}

TEST(StudyCli, AnExtendedStudyReusesItsCellsAndEqualsAFreshRunByteForByte) {
  const auto frequencies = [](const std::string& values) {
    return sweptStudy("  parameters:\n    control.natural_frequency: {values: [" + values +
                      "], unit: Hz}\n");
  };
  const std::string study = writeStudy("ext", frequencies("15, 25"));
  const std::string dir = runInto(study, "ext");
  const std::string first_csv = readFile(dir + "/cells.csv");
  const std::string first_hash = nlohmann::json::parse(readFile(dir + "/study.json"))["study_hash"];

  // A value added: the folder's four cells are reused, two run, and the result is a fresh
  // run's to the byte; the earlier study is kept whole beside it.
  writeFile(study, frequencies("15, 25, 35"));
  SimRun r = runSim({"study", study, "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("4 of 6 cells reused"), std::string::npos) << r.err;
  const std::string fresh = runInto(study, "ext-fresh");
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(fresh + "/cells.csv"));
  EXPECT_EQ(readFile(dir + "/summary.json"), readFile(fresh + "/summary.json"));
  EXPECT_EQ(readFile(dir + "/earlier/" + first_hash + "/cells.csv"), first_csv);

  // A study that leaves cells out is another study: refused in place (nothing moved), taken
  // from with --reuse into a new folder.
  writeFile(study, frequencies("25, 35"));
  r = runSim({"study", study, "--out", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2 of its cells are not cells of this one"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--reuse"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(fresh + "/cells.csv"));
  const std::string other = scratch("ext-other");
  r = runSim({"study", study, "--out", other, "--reuse", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("4 of 4 cells reused"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(other + "/cells.csv"), readFile(runInto(study, "ext-fresh2") + "/cells.csv"));

  // Cells of another robot configuration (one comment more is another text) or of another
  // build are never reused: refused, saying which, with nothing written.
  std::string config = readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  const std::string edited = scratch("archi-edited.yaml");
  writeFile(edited, config + "# retuned\n");
  const std::string refused = scratch("ext-refused");
  r = runSim({"study", study, "--out", refused, "--reuse", dir, "--config", edited});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("its robot configuration differs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(refused));
  auto identity = nlohmann::json::parse(readFile(dir + "/study.json"));
  identity["build"] = "0.0.9+0123456789ab";
  writeFile(dir + "/study.json", identity.dump(2));
  r = runSim({"study", study, "--out", refused, "--reuse", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("another build of nacelle-sim wrote it (0.0.9+0123456789ab"),
            std::string::npos)
      << r.err;
  writeFile(study, frequencies("15, 25, 35, 45"));
  r = runSim({"study", study, "--out", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot be reused: another build"), std::string::npos) << r.err;
}

TEST(StudyCli, AnExtendedDextarStudyReusesItsCrossings) {
  const std::string study = writeStudy("dext", kDextar);
  const std::string dir = runInto(study, "dext");
  std::string longer = kDextar;
  longer.replace(longer.find("[0.6, 0.8]"), 10, "[0.6, 0.8, 1.2]");
  writeFile(study, longer);
  const SimRun r = runSim({"study", study, "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("16 of 24 cells reused"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(dir + "/cells.csv"), readFile(runInto(study, "dext-fresh") + "/cells.csv"));
}

/// Pearson's correlation of `a` and `b`.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / static_cast<double>(a.size());
    mb += b[i] / static_cast<double>(b.size());
  }
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

TEST(StudyCli, TheShippedLatinHypercubeOverGainsAndMassesShowsTheMassesDecideThePeaks) {
  const std::string dir =
      runInto(std::string(NACELLE_SOURCE_DIR) + "/resources/studies/archi-gains-and-masses.yaml",
              "gains-and-masses");
  const auto cells = cellsOf(dir);
  ASSERT_EQ(cells.size(), 384u);
  const char* parameters[] = {"control.natural_frequency", "control.damping_ratio",
                              "simulation.plant.masses.carriage_mass",
                              "simulation.plant.masses.nacelle_mass"};
  std::map<std::string, std::vector<double>> min2;  // by column, min-2's cells
  for (const auto& c : cells) {
    ASSERT_EQ(c.at("status"), "ok");
    if (c.at("strategy") != "min-2") continue;
    for (const char* p : parameters) min2[p].push_back(std::stod(c.at(p)));
    min2["peak"].push_back(std::stod(c.at("peak")));
    min2["error"].push_back(std::stod(c.at("max_true_error_xy_mm")));
  }
  ASSERT_EQ(min2["peak"].size(), 128u);
  // The robot's masses move the force the move takes; the gains move how well it is
  // followed, hardly the force (the feed-forward carries it). Measured: 0.93 and 0.52 against
  // 0.09 and 0.18; the tracking error falls with the frequency (−0.62).
  EXPECT_GT(correlation(min2["simulation.plant.masses.carriage_mass"], min2["peak"]), 0.8);
  EXPECT_GT(correlation(min2["simulation.plant.masses.nacelle_mass"], min2["peak"]), 0.3);
  EXPECT_LT(std::abs(correlation(min2["control.natural_frequency"], min2["peak"])), 0.3);
  EXPECT_LT(correlation(min2["control.natural_frequency"], min2["error"]), -0.4);
  const SimRun plot = runSim({"study", "plot", dir});
  EXPECT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_GT(fs::file_size(dir + "/sweep.png"), 10000u);
  EXPECT_TRUE(fs::exists(dir + "/sweep.svg"));
}

}  // namespace
