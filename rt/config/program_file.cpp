#include "config/program_file.hpp"
#include "config/text_file.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace nacelle::config {
namespace {

using program::Program;
using program::Step;
using program::StepKind;

constexpr double kMaxSeconds = 600.0;      // nacelle-rt's longest move
constexpr double kMinMoveSeconds = 0.001;  // nacelle-rt's shortest: two control periods

class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw ConfigError(name_ + ": " + (where.empty() ? "" : where + ": ") + problem);
  }

  double number(const YAML::Node& node, const std::string& where) const {
    if (!node.IsDefined() || node.IsNull()) fail(where, "missing");
    if (!node.IsScalar()) fail(where, "must be a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(where, "'" + node.Scalar() + "' is not a number");
    }
    if (!std::isfinite(value)) fail(where, "must be finite, got " + node.Scalar());
    return value;
  }

  double seconds(const YAML::Node& node, const std::string& where, bool zero_allowed) const {
    const double s = number(node, where);
    if (s > kMaxSeconds || (zero_allowed ? s < 0.0 : !(s >= kMinMoveSeconds))) {
      std::ostringstream problem;
      problem << "must be in [" << (zero_allowed ? 0.0 : kMinMoveSeconds) << ", " << kMaxSeconds
              << "] s, got " << s;
      fail(where, problem.str());
    }
    return s;
  }

  std::string text(const YAML::Node& node, const std::string& where) const {
    if (!node.IsDefined() || node.IsNull()) fail(where, "missing");
    if (!node.IsScalar()) fail(where, "must be a word");
    return node.Scalar();
  }

  void onlyKeys(const YAML::Node& map, const std::string& where,
                const std::set<std::string>& allowed) const {
    for (const auto& entry : map) {
      const std::string key = entry.first.Scalar();
      if (allowed.count(key) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(where, "unknown key '" + key + "' (expected " + list + ")");
      }
    }
  }

 private:
  std::string name_;
};

Step readMove(const Reader& r, const YAML::Node& node, const std::string& where, bool dextar) {
  if (!node.IsMap()) r.fail(where, "must be a map {pose: [...], duration: s, profile: name}");
  r.onlyKeys(node, where, {"pose", "duration", "profile"});
  Step step;
  step.kind = StepKind::kMove;
  const YAML::Node pose = node["pose"];
  const std::size_t count = dextar ? 2 : 3;
  if (!pose.IsDefined()) r.fail(where + ": pose", "missing");
  if (!pose.IsSequence() || pose.size() != count)
    r.fail(where + ": pose", dextar ? "must be [x, y] (m)" : "must be [x, y, theta] (m, m, rad)");
  for (std::size_t i = 0; i < count; ++i)
    step.pose[static_cast<Eigen::Index>(i)] =
        r.number(pose[i], where + ": pose[" + std::to_string(i) + "]");
  step.duration = r.seconds(node["duration"], where + ": duration", false);
  if (node["profile"].IsDefined()) {
    const std::string name = r.text(node["profile"], where + ": profile");
    const auto profile = trajectory::parseProfile(name);
    if (!profile)
      r.fail(where + ": profile", "unknown profile '" + name + "' (sine-ramp, cycloidal, quintic)");
    step.profile = *profile;
  }
  return step;
}

}  // namespace

program::Program parseProgram(const std::string& text, const std::string& name,
                              const std::string& robot) {
  const Reader r(name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    r.fail("", std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) r.fail("", "not a nacelle-program (expected a YAML map)");
  r.onlyKeys(root, "", {"format", "version", "robot", "steps", "repeat"});
  if (!root["format"].IsDefined() || r.text(root["format"], "format") != "nacelle-program")
    r.fail("format", "must be nacelle-program (is this a program file?)");
  const double version = r.number(root["version"], "version");
  if (version != kProgramVersion) {
    std::ostringstream problem;
    problem << "version " << version << " is not supported (this Nacelle reads " << kProgramVersion
            << ")";
    r.fail("version", problem.str());
  }
  Program program;
  program.robot = r.text(root["robot"], "robot");
  if (program.robot != "archi" && program.robot != "dextar")
    r.fail("robot", "unknown robot '" + program.robot + "' (archi, dextar)");
  if (!robot.empty() && program.robot != robot)
    r.fail("robot", "a program for " + program.robot + ", not for " + robot);
  const bool dextar = program.robot == "dextar";
  if (root["repeat"].IsDefined()) {
    const double repeat = r.number(root["repeat"], "repeat");
    if (repeat != std::floor(repeat) || repeat < 1 || repeat > kMaxProgramRepeat)
      r.fail("repeat", "must be a whole number in [1, " + std::to_string(kMaxProgramRepeat) +
                           "], got " + root["repeat"].Scalar());
    program.repeat = static_cast<int>(repeat);
  }
  const YAML::Node steps = root["steps"];
  if (!steps.IsDefined() || steps.IsNull()) r.fail("steps", "missing");
  if (!steps.IsSequence() || steps.size() == 0) r.fail("steps", "must be a non-empty list");
  if (steps.size() > static_cast<std::size_t>(kMaxProgramSteps))
    r.fail("steps", "more than " + std::to_string(kMaxProgramSteps) + " steps");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const YAML::Node s = steps[i];
    std::string where = "step " + std::to_string(i + 1);
    if (!s.IsMap() || s.size() != 1)
      r.fail(where, "must be one of {move: …}, {dwell: s}, {strategy: …}, {crossing: {}}");
    const std::string kind = s.begin()->first.Scalar();
    const YAML::Node body = s.begin()->second;
    where += " (" + kind + ")";
    if (kind == "move") {
      program.steps.push_back(readMove(r, body, where, dextar));
    } else if (kind == "dwell") {
      Step step;
      step.kind = StepKind::kDwell;
      step.duration = r.seconds(body, where, true);
      program.steps.push_back(step);
    } else if (kind == "strategy") {
      if (dextar) r.fail(where, "DexTAR has no force distribution: ARCHI programs only");
      if (!body.IsMap()) r.fail(where, "must be a map {name: two-arm|min-2|min-inf, blend: s}");
      r.onlyKeys(body, where, {"name", "blend"});
      Step step;
      step.kind = StepKind::kStrategy;
      const std::string strategy = r.text(body["name"], where + ": name");
      const auto parsed = distribution::parseStrategy(strategy);
      if (!parsed)
        r.fail(where + ": name", "unknown strategy '" + strategy + "' (two-arm, min-2, min-inf)");
      step.strategy = *parsed;
      if (body["blend"].IsDefined()) {
        step.blend = r.number(body["blend"], where + ": blend");
        if (step.blend < 0.0 || step.blend > 2.0) {
          std::ostringstream problem;
          problem << "must be in [0, 2] s, got " << step.blend;
          r.fail(where + ": blend", problem.str());
        }
      }
      program.steps.push_back(step);
    } else if (kind == "crossing") {
      if (!dextar) r.fail(where, "the singularity crossing is DexTAR's: DexTAR programs only");
      if (!(body.IsNull() || (body.IsMap() && body.size() == 0)))
        r.fail(where, "takes no settings: write {crossing: {}}");
      Step step;
      step.kind = StepKind::kCrossing;
      program.steps.push_back(step);
    } else {
      r.fail("step " + std::to_string(i + 1), "unknown step '" + kind + "' (move, dwell, " +
                                                  (dextar ? "crossing" : "strategy") + ")");
    }
  }
  return program;
}

program::Program loadProgram(const std::filesystem::path& file, const std::string& robot) {
  return parseProgram(readTextFile(file, "program file"), file.string(), robot);
}

std::string programYaml(const program::Program& program) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "nacelle-program" << YAML::Key
      << "version" << YAML::Value << kProgramVersion << YAML::Key << "robot" << YAML::Value
      << program.robot;
  out << YAML::Key << "steps" << YAML::Value << YAML::BeginSeq;
  const bool dextar = program.robot == "dextar";
  for (const Step& s : program.steps) {
    out << YAML::BeginMap << YAML::Key << program::stepName(s.kind) << YAML::Value;
    switch (s.kind) {
      case StepKind::kMove:
        out << YAML::Flow << YAML::BeginMap << YAML::Key << "pose" << YAML::Value << YAML::Flow
            << YAML::BeginSeq << s.pose.x() << s.pose.y();
        if (!dextar) out << s.pose.z();
        out << YAML::EndSeq << YAML::Key << "duration" << YAML::Value << s.duration << YAML::Key
            << "profile" << YAML::Value << std::string(trajectory::profileName(s.profile))
            << YAML::EndMap;
        break;
      case StepKind::kDwell:
        out << s.duration;
        break;
      case StepKind::kStrategy:
        out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value
            << std::string(distribution::strategyName(s.strategy)) << YAML::Key << "blend"
            << YAML::Value << s.blend << YAML::EndMap;
        break;
      case StepKind::kCrossing:
        out << YAML::Flow << YAML::BeginMap << YAML::EndMap;
        break;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "repeat" << YAML::Value << program.repeat << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace nacelle::config
