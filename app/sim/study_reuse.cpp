// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/study_reuse.hpp"

#include <fstream>

#include "config/config_error.hpp"
#include "config/text_file.hpp"
#include "sim/build_id.hpp"
#include "sim/number_list.hpp"
#include "sim/study_file.hpp"
#include "sim/study_results.hpp"

namespace nacelle::sim {

namespace fs = std::filesystem;
using nlohmann::json;

CellModel currentCellModel(const std::string& robot, const std::string& config_text) {
  // The configuration's own hash (studyHash of no study): its text, comments and all, so that
  // any edit counts as another model; a study's reuse is worth less than a doubt about it.
  return {robot, studyHash("", config_text), buildId()};
}

CellModel cellModelOf(const json& identity) {
  const auto text = [&identity](const char* key) {
    return identity.contains(key) && identity[key].is_string() ? identity[key].get<std::string>()
                                                               : std::string();
  };
  return {text("robot"), text("robot_config_hash"), text("build")};
}

std::string whyNotReusable(const CellModel& earlier, const CellModel& now) {
  if (earlier.build.empty() || earlier.config_hash.empty())
    return "an older nacelle-sim wrote it, without the build and configuration it used";
  if (earlier.robot != now.robot) return "it is a study of " + earlier.robot + ", not " + now.robot;
  if (earlier.config_hash != now.config_hash)
    return "its robot configuration differs (hash " + earlier.config_hash + ", this one " +
           now.config_hash + ")";
  if (earlier.build != now.build)
    return "another build of nacelle-sim wrote it (" + earlier.build + ", this is " + now.build +
           "): its code may compute a cell differently";
  return {};
}

json readResultIdentity(const fs::path& dir) {
  const fs::path file = dir / "study.json";
  std::ifstream in(file);
  if (!in) throw UsageError(dir.string() + ": not a study result (no study.json)");
  try {
    json j = json::parse(in);
    if (!j.is_object() || !j.contains("study_hash") || !j["study_hash"].is_string() ||
        !j.contains("cells") || !j["cells"].is_number_unsigned() || !j.contains("robot") ||
        (j["robot"] != "archi" && j["robot"] != "dextar"))
      throw UsageError(file.string() + ": not a study identity");
    return j;
  } catch (const json::exception&) {
    throw UsageError(file.string() + ": not valid JSON");
  }
}

StudySpec resultStudy(const fs::path& dir) {
  const fs::path file = dir / "study.yaml";
  try {
    return parseStudy(config::readTextFile(file, "study file"), file.string());
  } catch (const config::ConfigError& e) {
    throw UsageError(dir.string() + ": not a study result this nacelle-sim reads (" + e.what() +
                     ")");
  }
}

ReusableCells loadReusableCells(const fs::path& dir, const CellModel& now) {
  const json identity = readResultIdentity(dir);
  const std::string why = whyNotReusable(cellModelOf(identity), now);
  if (!why.empty())
    throw UsageError("--reuse: the cells in " + dir.string() + " cannot be reused: " + why);
  const StudySpec spec = resultStudy(dir);
  const fs::path csv = dir / "cells.csv";
  if (!fs::exists(csv)) return {};
  return ReusableCells(studyColumns(spec),
                       readCellRows(csv.string(), spec, identity["cells"].get<std::size_t>()));
}

fs::path setAsideEarlierStudy(const fs::path& dir, const std::string& hash) {
  // A folder of its own each time: the same study set aside twice (A, B, A, B) keeps both.
  fs::path aside = dir / "earlier" / hash;
  for (int n = 2; fs::exists(aside); ++n)
    aside = dir / "earlier" / (hash + "-" + std::to_string(n));
  std::error_code error;
  fs::create_directories(aside, error);
  if (error) throw UsageError(aside.string() + ": cannot create (" + error.message() + ")");
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || name == ".nacelle-sim.lock") continue;
    fs::rename(entry.path(), aside / name, error);
    if (error)
      throw UsageError(entry.path().string() + ": cannot move into " + aside.string() + " (" +
                       error.message() + ")");
  }
  return aside;
}

}  // namespace nacelle::sim
