// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/excitation_file.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

namespace nacelle::identify {
namespace {

using nlohmann::json;

json rows(const trajectory::FourierCoefficients& m) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(row);
  }
  return out;
}

[[noreturn]] void bad(const std::filesystem::path& file, const std::string& why) {
  throw BadExcitationFile(file.string() + ": " + why);
}

double finite(const std::filesystem::path& file, const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) bad(file, std::string(key) + ": expected a number");
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) bad(file, std::string(key) + ": not finite");
  return v;
}

trajectory::FourierCoefficients matrix(const std::filesystem::path& file, const json& j,
                                       const char* key, int coordinates) {
  if (!j.contains(key) || !j[key].is_array() || static_cast<int>(j[key].size()) != coordinates)
    bad(file, std::string(key) + ": expected " + std::to_string(coordinates) +
                  " rows, one per coordinate");
  const json& m = j[key];
  const std::size_t harmonics = m[0].is_array() ? m[0].size() : 0;
  if (harmonics < 1 || harmonics > static_cast<std::size_t>(trajectory::kMaxHarmonics))
    bad(file, std::string(key) + ": expected 1 to 8 harmonics a row");
  trajectory::FourierCoefficients out(coordinates, static_cast<Eigen::Index>(harmonics));
  for (int r = 0; r < coordinates; ++r) {
    if (!m[static_cast<std::size_t>(r)].is_array() ||
        m[static_cast<std::size_t>(r)].size() != harmonics)
      bad(file, std::string(key) + ": every row needs " + std::to_string(harmonics) + " numbers");
    for (std::size_t h = 0; h < harmonics; ++h) {
      const json& v = m[static_cast<std::size_t>(r)][h];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        bad(file, std::string(key) + ": row " + std::to_string(r + 1) +
                      " has a value that is "
                      "not a finite number");
      out(r, static_cast<Eigen::Index>(h)) = v.get<double>();
    }
  }
  return out;
}

}  // namespace

void writeExcitationFile(const std::filesystem::path& file, const ExcitationFile& e) {
  const json j = {{"format", "nacelle-excitation"},
                  {"version", 1},
                  {"robot", e.robot},
                  {"start", {e.start[0], e.start[1], e.start[2]}},
                  {"period", e.period},
                  {"periods", e.periods},
                  {"a", rows(e.a)},
                  {"b", rows(e.b)},
                  {"condition_number", e.condition_number}};
  std::ofstream out(file);
  out << j.dump(2) << '\n';
  if (!out) throw BadExcitationFile("cannot write " + file.string());
}

ExcitationFile readExcitationFile(const std::filesystem::path& file, const std::string& robot) {
  std::ifstream in(file);
  if (!in) bad(file, "cannot be read");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    bad(file, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "nacelle-excitation")
    bad(file, "not an excitation (format: nacelle-excitation)");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"] != 1)
    bad(file, "version: expected 1");
  ExcitationFile e;
  e.robot = j.value("robot", "");
  if (e.robot != "archi" && e.robot != "dextar") bad(file, "robot: expected archi or dextar");
  if (!robot.empty() && e.robot != robot)
    bad(file, "an excitation of " + e.robot + ", not of " + robot);
  if (!j.contains("start") || !j["start"].is_array() || j["start"].size() != 3)
    bad(file, "start: expected [x, y, theta]");
  for (std::size_t i = 0; i < 3; ++i) {
    if (!j["start"][i].is_number() || !std::isfinite(j["start"][i].get<double>()))
      bad(file, "start: a coordinate is not a finite number");
    e.start[i] = j["start"][i].get<double>();
  }
  e.period = finite(file, j, "period");
  if (!j.contains("periods") || !j["periods"].is_number_integer())
    bad(file, "periods: expected a whole number");
  e.periods = j["periods"].get<int>();
  const int coordinates = e.robot == "archi" ? 3 : 2;
  e.a = matrix(file, j, "a", coordinates);
  e.b = matrix(file, j, "b", coordinates);
  if (e.b.cols() != e.a.cols()) bad(file, "a and b need as many harmonics");
  if (const char* problem = trajectory::seriesProblem(e.a, e.b, e.period, e.periods))
    bad(file, problem);
  e.condition_number = j.contains("condition_number") && j["condition_number"].is_number()
                           ? j["condition_number"].get<double>()
                           : 0.0;
  return e;
}

trajectory::CartesianExcitation archiExcitation(const ExcitationFile& f) {
  trajectory::CartesianExcitation e;
  e.start = archi::Pose(f.start[0], f.start[1], f.start[2]);
  e.period = f.period;
  e.periods = f.periods;
  e.a = f.a;
  e.b = f.b;
  return e;
}

trajectory::FiveBarExcitation fiveBarExcitation(const ExcitationFile& f) {
  trajectory::FiveBarExcitation e;
  e.start = five_bar::Point(f.start[0], f.start[1]);
  e.period = f.period;
  e.periods = f.periods;
  e.a = f.a;
  e.b = f.b;
  return e;
}

namespace {

/// Either robot's series and timing into a file of `robot`'s; its start is the caller's.
template <class Excitation>
ExcitationFile seriesFile(const char* robot, const Excitation& e, double condition_number) {
  ExcitationFile f;
  f.robot = robot;
  f.period = e.period;
  f.periods = e.periods;
  f.a = e.a;
  f.b = e.b;
  f.condition_number = condition_number;
  return f;
}

}  // namespace

ExcitationFile excitationFile(const trajectory::CartesianExcitation& e, double condition_number) {
  ExcitationFile f = seriesFile("archi", e, condition_number);
  for (int i = 0; i < 3; ++i) f.start[i] = e.start[i];
  return f;
}

ExcitationFile excitationFile(const trajectory::FiveBarExcitation& e, double condition_number) {
  ExcitationFile f = seriesFile("dextar", e, condition_number);
  f.start[0] = e.start.x();
  f.start[1] = e.start.y();
  return f;
}

}  // namespace nacelle::identify
