// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/study_file.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include "config/yaml_reader.hpp"

namespace nacelle::sim {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace study_file {
namespace {

using config::YamlField;

constexpr double kMinMoveSeconds = 0.001;  // nacelle-rt's shortest: two control periods
// A study's moves cross a workspace of a metre or so: 400 meant milliseconds, and a minute is
// already a crawl (its cells would run at a few a second).
constexpr double kMaxStudyMoveSeconds = 60.0;
// An orientation beyond a turn either way is degrees typed for radians (90 for a quarter turn).
constexpr double kMaxTheta = 2.0 * 3.14159265358979323846;
// Far beyond ARCHI's reach (its rails are under 3 m): a study is refused there, not left to
// fill a table with "unreachable".
constexpr double kFar = 100.0;

int wholeNumber(const YamlField& field, int low, int high) {
  const double v = field.number();
  if (v != std::floor(v) || v < low || v > high)
    field.fail("must be a whole number in [" + std::to_string(low) + ", " + std::to_string(high) +
               "], got " + config::shortened(field.text()));
  return static_cast<int>(v);
}

/// A number or a non-empty list of numbers, each in [low, high].
std::vector<double> numbers(const YamlField& field, double low, double high,
                            const std::string& unit) {
  if (!field.present()) field.fail("missing");
  if (field.isScalar()) return {field.number(low, high, unit)};
  if (!field.isList() || field.size() == 0) field.fail("must be a number or a non-empty list");
  std::vector<double> out;
  for (std::size_t i = 0; i < field.size(); ++i) out.push_back(field.at(i).number(low, high, unit));
  return out;
}

archi::Pose pose(const YamlField& field) {
  if (!field.present()) field.fail("missing");
  if (!field.isList() || field.size() != 3) field.fail("must be [x, y, theta] (m, m, rad)");
  return {field.at(0).number(-kFar, kFar, "m"), field.at(1).number(-kFar, kFar, "m"),
          field.at(2).number(-kMaxTheta, kMaxTheta, "rad")};
}

StudyAxis axis(const YamlField& field) {
  if (!field.isMap()) field.fail("must be a map {from: m, to: m, count: n}");
  field.onlyKeys({"from", "to", "count"});
  StudyAxis a;
  a.from = field.at("from").number(-kFar, kFar, "m");
  a.to = field.at("to").number(-kFar, kFar, "m");
  a.count = wholeNumber(field.at("count"), 1, 10000);
  return a;
}

void range(const YamlField& field, double out[2], const std::string& unit, double limit = kFar) {
  if (!field.isList() || field.size() != 2) field.fail("must be [low, high] (" + unit + ")");
  out[0] = field.at(0).number(-limit, limit, unit);
  out[1] = field.at(1).number(-limit, limit, unit);
  if (!(out[0] <= out[1])) field.fail("low must not exceed high");
}

/// A draw {distribution, spread}: a fraction of the model's value, or (`unit` given) an
/// amount in that unit, at most `largest` (uniform) or a third of it (normal, clipped at 3).
ScaleDraw scaleDraw(const YamlField& field, const char* unit = "", double largest = 0.9) {
  ScaleDraw d;
  if (!field.present()) return d;
  if (!field.isMap())
    field.fail(std::string("must be a map {distribution: uniform|normal, spread: ") +
               (*unit != '\0' ? unit : "fraction") + "}");
  field.onlyKeys({"distribution", "spread"});
  const YamlField kind = field.at("distribution");
  const std::string name = kind.text();
  if (name == "uniform") {
    d.distribution = Distribution::kUniform;
  } else if (name == "normal") {
    d.distribution = Distribution::kNormal;
  } else {
    kind.fail("unknown distribution " + config::inQuotes(name) + " (uniform, normal)");
  }
  // Half a model's mass either way is already another robot; a normal draw is clipped at
  // 3 spreads so no draw reaches zero mass.
  d.spread = field.at("spread").number(0.0, name == "normal" ? largest / 3.0 : largest, unit);
  d.enabled = true;
  return d;
}

std::size_t checkedSize(const YamlField& root, double cells) {
  if (cells > static_cast<double>(kMaxStudyCells))
    root.fail("describes " + std::to_string(static_cast<long long>(cells)) + " cells, more than " +
              std::to_string(kMaxStudyCells));
  return static_cast<std::size_t>(cells);
}

StudySpec parseDextar(const YamlField& root, StudySpec spec) {
  // The crossing map's range: below 0.4 s the turn at Pf asks more than the motors have.
  spec.durations = numbers(root.at("durations"), 0.4, 20.0, "s");
  const YamlField eta = root.at("eta");
  if (!eta.isMap()) eta.fail("must be a map {magnitudes: [N·m, ...], signs: [1, -1]}");
  eta.onlyKeys({"magnitudes", "signs"});
  // The torque limit of the shipped DexTAR; a configuration with a lower one is checked again
  // when the study runs.
  spec.eta_magnitudes = numbers(eta.at("magnitudes"), 0.0, 8.0, "N·m");
  const YamlField signs = eta.at("signs");
  if (signs.present()) {
    spec.eta_signs.clear();
    for (const double s : numbers(signs, -1.0, 1.0, "")) {
      if (s != 1.0 && s != -1.0) signs.fail("each sign must be 1 or -1");
      spec.eta_signs.push_back(static_cast<int>(s));
    }
  }
  const YamlField scales = root.at("stiffness_scales");
  if (scales.present()) spec.stiffness_scales = numbers(scales, 0.01, 100.0, "");
  const YamlField loop = root.at("loop");
  if (loop.present()) {
    spec.loop = loop.text();
    if (spec.loop != "rigid" && spec.loop != "compliant")
      loop.fail("expected rigid or compliant, got " + config::inQuotes(spec.loop));
    if (spec.loop == "rigid")
      for (const double s : spec.stiffness_scales)
        if (s != 1.0) scales.fail("the loop is rigid: stiffness scales need loop: compliant");
  }
  const YamlField trackers = root.at("trackers");
  if (trackers.present()) {
    if (!trackers.isList() || trackers.size() == 0) trackers.fail("must be a non-empty list");
    spec.trackers.clear();
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      const YamlField t = trackers.at(i);
      if (t.text() != "coasting" && t.text() != "velocity")
        t.fail("expected coasting or velocity, got " + config::inQuotes(t.text()));
      spec.trackers.push_back(t.text());
    }
  }
  checkedSize(root, static_cast<double>(spec.durations.size()) *
                        static_cast<double>(spec.eta_magnitudes.size()) *
                        static_cast<double>(spec.eta_signs.size()) *
                        static_cast<double>(spec.stiffness_scales.size()) *
                        static_cast<double>(spec.trackers.size()) *
                        static_cast<double>(spec.sweep.pointCount()));
  return spec;
}

}  // namespace
}  // namespace study_file

namespace {

using config::YamlField;

/// ARCHI's moves: from one start to a grid's or a random box's goals, or start-goal pairs.
void parseMoves(const YamlField& root, StudySpec& spec) {
  using namespace study_file;
  const YamlField moves = root.at("moves");
  if (!moves.present()) moves.fail("missing");
  if (!moves.isMap())
    moves.fail(
        "must be a map {start: [x, y, theta], grid: {...} or random: {...}}, or "
        "{pairs: [[start, goal], ...]}");
  moves.onlyKeys({"start", "grid", "random", "pairs"});
  const YamlField grid = moves.at("grid"), random = moves.at("random"), pairs = moves.at("pairs");
  if (static_cast<int>(grid.present()) + random.present() + pairs.present() != 1)
    moves.fail(
        "needs exactly one of grid: {x, y, theta}, random: {count, x, y, theta} or "
        "pairs: [[start, goal], ...]");
  if (pairs.present()) {
    if (moves.at("start").present())
      moves.at("start").fail("not with pairs: each pair gives its own start");
    if (!pairs.isList() || pairs.size() == 0)
      pairs.fail("must be a list of [[x, y, theta], [x, y, theta]] (start, goal)");
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const YamlField pair = pairs.at(i);
      if (!pair.isList() || pair.size() != 2)
        pair.fail("must be [[x, y, theta], [x, y, theta]] (start, goal)");
      spec.pairs.emplace_back(pose(pair.at(0)), pose(pair.at(1)));
    }
  } else {
    spec.start = pose(moves.at("start"));
  }
  if (pairs.present()) {
    // each pair is a move of its own
  } else if (grid.present()) {
    if (!grid.isMap()) grid.fail("must be a map {x: {...}, y: {...}, theta: rad or [rad, ...]}");
    grid.onlyKeys({"x", "y", "theta"});
    spec.grid_x = axis(grid.at("x"));
    spec.grid_y = axis(grid.at("y"));
    spec.grid_theta = numbers(grid.at("theta"), -kMaxTheta, kMaxTheta, "rad");
  } else {
    if (!random.isMap())
      random.fail("must be a map {count: n, x: [m, m], y: [m, m], theta: [rad, rad]}");
    random.onlyKeys({"count", "x", "y", "theta"});
    spec.random = true;
    spec.random_count = wholeNumber(random.at("count"), 1, 1000000);
    range(random.at("x"), spec.box_x, "m");
    range(random.at("y"), spec.box_y, "m");
    range(random.at("theta"), spec.box_theta, "rad", kMaxTheta);
  }
}

void parseProfiles(const YamlField& root, StudySpec& spec) {
  const YamlField profiles = root.at("profiles");
  if (!profiles.present()) {
    spec.profiles = {trajectory::ProfileKind::kSineRamp};
  } else {
    if (!profiles.isList() || profiles.size() == 0) profiles.fail("must be a non-empty list");
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      const YamlField p = profiles.at(i);
      const auto kind = trajectory::parseProfile(p.text());
      if (!kind)
        p.fail("unknown profile " + config::inQuotes(p.text()) +
               " (sine-ramp, cycloidal, quintic)");
      spec.profiles.push_back(*kind);
    }
  }
}

void parseStrategies(const YamlField& root, StudySpec& spec) {
  const YamlField strategies = root.at("strategies");
  if (!strategies.present()) {
    spec.strategies.assign(std::begin(distribution::kAllStrategies),
                           std::end(distribution::kAllStrategies));
  } else {
    if (!strategies.isList() || strategies.size() == 0) strategies.fail("must be a non-empty list");
    std::set<distribution::Strategy> seen;
    for (std::size_t i = 0; i < strategies.size(); ++i) {
      const YamlField s = strategies.at(i);
      const auto strategy = distribution::parseStrategy(s.text());
      if (!strategy)
        s.fail("unknown strategy " + config::inQuotes(s.text()) + " (two-arm, min-2, min-inf)");
      if (!seen.insert(*strategy).second) s.fail("given twice");
      spec.strategies.push_back(*strategy);
    }
  }
}

/// The plant's draws: how many per move, and the spread of each parameter drawn.
void parseUncertainty(const YamlField& root, StudySpec& spec) {
  using namespace study_file;
  const YamlField uncertainty = root.at("uncertainty");
  if (uncertainty.present()) {
    if (!uncertainty.isMap())
      uncertainty.fail(
          "must be a map {samples: n, mass: {...}, inertia: {...}, friction: {...}, "
          "offsets: {...}}");
    uncertainty.onlyKeys({"samples", "mass", "inertia", "friction", "offsets"});
    spec.samples = wholeNumber(uncertainty.at("samples"), 1, 100000);
    spec.mass = scaleDraw(uncertainty.at("mass"));
    spec.inertia = scaleDraw(uncertainty.at("inertia"));
    spec.friction = scaleDraw(uncertainty.at("friction"));
    // Encoder offsets of up to 5 mm (3 spreads of a normal draw): beyond, the stroke margins
    // and the start's pose are another robot's.
    spec.offsets = scaleDraw(uncertainty.at("offsets"), "m", 0.005);
    if (!spec.mass.enabled && !spec.inertia.enabled && !spec.friction.enabled &&
        !spec.offsets.enabled)
      uncertainty.fail("draws nothing: give mass, inertia, friction or offsets");
  }
}

/// "control.natural_frequency" or "simulation.drive_offsets[2]": words and dots, an optional
/// 1-based index. Sets `config_key` and `index`; false if the key is not of that form.
bool splitKey(const std::string& key, std::string& config_key, std::size_t& index) {
  const std::size_t bracket = key.find('[');
  config_key = key.substr(0, bracket);
  index = 0;
  if (bracket != std::string::npos) {
    if (key.back() != ']' || bracket + 2 >= key.size()) return false;
    const std::string digits = key.substr(bracket + 1, key.size() - bracket - 2);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 3)
      return false;
    index = static_cast<std::size_t>(std::stoul(digits));
    if (index == 0) return false;
  }
  if (config_key.empty() || config_key.front() == '.' || config_key.back() == '.' ||
      config_key.find("..") != std::string::npos)
    return false;
  return config_key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_.") ==
         std::string::npos;
}

/// One sweep parameter: a grid's {values: [...], unit} or {from, to, count, spacing, unit}, a
/// design's {from, to, spacing, unit}.
SweepParameter sweepParameter(const std::string& robot, const std::string& key,
                              const YamlField& field, SweepDesign design,
                              const std::string& file_name) {
  using namespace study_file;
  SweepParameter p;
  p.key = key;
  p.origin = file_name + ":" + std::to_string(field.line()) + ": " + field.path();
  if (!splitKey(key, p.config_key, p.index))
    field.fail(
        "is not a key of the robot configuration (words and dots, e.g. "
        "control.natural_frequency, with [N] for one element of a list)");
  const bool setting = isStudySetting(robot, key);
  if (setting) p.config_key.clear();
  const bool grid = design == SweepDesign::kGrid;
  if (!field.isMap())
    field.fail(grid ? "must be a map {values: [...], unit: U} or {from, to, count, spacing: "
                      "linear|log, unit: U}"
                    : "must be a map {from, to, spacing: linear|log, unit: U}");
  if (grid)
    field.onlyKeys({"values", "from", "to", "count", "spacing", "unit"});
  else
    field.onlyKeys({"from", "to", "spacing", "unit"});
  const YamlField unit = field.at("unit");
  if (unit.present()) {
    p.unit = unit.text();
  } else if (setting) {
    p.unit = "1";
  } else {
    field.fail("needs its unit (unit: as the robot configuration's entry, e.g. Hz or kg)");
  }
  const YamlField spacing = field.at("spacing");
  if (spacing.present()) {
    if (spacing.text() != "linear" && spacing.text() != "log")
      spacing.fail("expected linear or log, got " + config::inQuotes(spacing.text()));
    p.log = spacing.text() == "log";
  }
  // The values' physical range is the robot configuration's, checked when the study runs
  // (with this key's line): here only that they are numbers.
  constexpr double kAny = 1e300;
  if (grid && field.at("values").present()) {
    if (field.at("from").present() || field.at("count").present() || spacing.present())
      field.fail("give values: [...] or from, to, count: not both");
    p.values = numbers(field.at("values"), -kAny, kAny, p.unit);
  } else {
    p.from = field.at("from").number(-kAny, kAny, p.unit);
    p.to = field.at("to").number(-kAny, kAny, p.unit);
    if (p.log && !(p.from > 0.0 && p.to > 0.0))
      field.fail("spacing: log needs from and to above 0");
    if (grid) {
      const int count = wholeNumber(field.at("count"), 1, 10000);
      for (int i = 0; i < count; ++i) {
        const double t = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
        p.values.push_back(p.log ? p.from * std::pow(p.to / p.from, t)
                                 : p.from + (p.to - p.from) * t);
      }
      // The ends exactly as written, not as pow and a sum round them.
      p.values.back() = count == 1 ? p.from : p.to;
      p.values.front() = p.from;
    }
  }
  if (setting && key == "accel_fraction") {
    const auto check = [&](double v) {
      if (!(v > 0.0 && v <= 0.5)) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        field.fail(std::string("accel_fraction must be in (0, 0.5], got ") + text);
      }
    };
    for (const double v : p.values) check(v);
    if (!grid) {
      check(p.from);
      check(p.to);
    }
  }
  return p;
}

/// sweep: {design: grid | latin-hypercube | sobol, points: n, seed: s, parameters: {...}}.
void parseSweep(const YamlField& root, StudySpec& spec, const std::string& file_name) {
  using namespace study_file;
  const YamlField sweep = root.at("sweep");
  if (!sweep.present()) return;
  if (!sweep.isMap())
    sweep.fail(
        "must be a map {design: grid|latin-hypercube|sobol, points: n, seed: s, "
        "parameters: {KEY: {...}, ...}}");
  sweep.onlyKeys({"design", "points", "seed", "parameters"});
  StudySweep& s = spec.sweep;
  const YamlField design = sweep.at("design");
  const std::string kind = design.present() ? design.text() : "grid";
  if (kind == "grid") {
    s.design = SweepDesign::kGrid;
  } else if (kind == "latin-hypercube") {
    s.design = SweepDesign::kLatinHypercube;
  } else if (kind == "sobol") {
    s.design = SweepDesign::kSobol;
  } else {
    design.fail("expected grid, latin-hypercube or sobol, got " + config::inQuotes(kind));
  }
  const bool grid = s.design == SweepDesign::kGrid;
  if (grid) {
    if (sweep.at("points").present()) sweep.at("points").fail("a grid's points are its values");
    if (sweep.at("seed").present()) sweep.at("seed").fail("a grid draws nothing");
  } else {
    s.points = static_cast<std::size_t>(
        wholeNumber(sweep.at("points"), 2, static_cast<int>(kMaxSweepPoints)));
    const YamlField seed = sweep.at("seed");
    s.seed =
        seed.present() ? static_cast<std::uint64_t>(wholeNumber(seed, 0, 2147483647)) : spec.seed;
  }
  const YamlField parameters = sweep.at("parameters");
  if (!parameters.isMap() || parameters.size() == 0)
    parameters.fail("must be a map of at least one KEY: {...}");
  for (const auto& [key, field] : parameters.entries())
    s.parameters.push_back(sweepParameter(spec.robot, key, field, s.design, file_name));
  if (s.design == SweepDesign::kSobol && s.parameters.size() > kMaxSobolParameters)
    parameters.fail("a Sobol design takes at most " + std::to_string(kMaxSobolParameters) +
                    " parameters (latin-hypercube takes any number)");
  const double points = grid ? [&] {
    double n = 1.0;
    for (const SweepParameter& p : s.parameters) n *= static_cast<double>(p.values.size());
    return n;
  }()
                             : static_cast<double>(s.points);
  if (points > static_cast<double>(kMaxSweepPoints))
    sweep.fail("has " + std::to_string(static_cast<long long>(points)) + " points, more than " +
               std::to_string(kMaxSweepPoints));
}

/// Refuses a study of more cells than a run can hold (said with its count).
void checkCellCount(const YamlField& root, const StudySpec& spec) {
  using namespace study_file;
  const double moves_count = !spec.pairs.empty() ? static_cast<double>(spec.pairs.size())
                             : spec.random
                                 ? spec.random_count
                                 : static_cast<double>(spec.grid_x.count) * spec.grid_y.count *
                                       static_cast<double>(spec.grid_theta.size());
  double per_case = 0.0;
  for (const auto s : spec.strategies)
    per_case +=
        s == distribution::Strategy::kTwoArmLike ? static_cast<double>(spec.preloads.size()) : 1.0;
  const double cells = moves_count * static_cast<double>(spec.durations.size()) *
                       static_cast<double>(spec.profiles.size()) * spec.samples * per_case *
                       static_cast<double>(spec.sweep.pointCount());
  checkedSize(root, cells);
}

}  // namespace

StudySpec parseStudy(const std::string& text, const std::string& name) {
  using namespace study_file;
  const config::YamlFile file(name, text);
  const YamlField root = file.root();
  if (!root.isMap()) root.fail("not a nacelle-study (expected a YAML map)");
  const YamlField format = root.at("format");
  if (!format.present() || format.text() != "nacelle-study")
    format.fail("must be nacelle-study (is this a study file?)");
  const YamlField version = root.at("version");
  if (version.number() != kStudyVersion)
    version.fail("version " + config::shortened(version.text()) +
                 " is not supported (this Nacelle reads " + std::to_string(kStudyVersion) + ")");
  const YamlField robot = root.at("robot");
  StudySpec spec;
  spec.robot = robot.text();
  if (spec.robot != "archi" && spec.robot != "dextar")
    robot.fail("unknown robot " + config::inQuotes(spec.robot) + " (archi, dextar)");
  if (spec.robot == "dextar") {
    root.onlyKeys({"format", "version", "robot", "seed", "durations", "eta", "stiffness_scales",
                   "trackers", "loop", "sweep"});
  } else {
    root.onlyKeys({"format", "version", "robot", "seed", "moves", "durations", "profiles",
                   "strategies", "preload", "uncertainty", "sweep"});
  }
  const YamlField seed = root.at("seed");
  // Whole numbers a double holds exactly, so the seed reads the same everywhere.
  if (seed.present()) spec.seed = static_cast<std::uint64_t>(wholeNumber(seed, 0, 2147483647));
  parseSweep(root, spec, name);
  if (spec.robot == "dextar") return parseDextar(root, spec);

  parseMoves(root, spec);
  spec.durations = numbers(root.at("durations"), kMinMoveSeconds, kMaxStudyMoveSeconds, "s");

  parseProfiles(root, spec);
  parseStrategies(root, spec);
  const YamlField preload = root.at("preload");
  if (preload.present()) spec.preloads = numbers(preload, -750.0, 750.0, "N");

  parseUncertainty(root, spec);
  checkCellCount(root, spec);
  return spec;
}

}  // namespace nacelle::sim
