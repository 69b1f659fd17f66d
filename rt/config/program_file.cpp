// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/program_file.hpp"
#include "config/text_file.hpp"
#include "config/yaml_reader.hpp"

#include <cmath>

#include <yaml-cpp/yaml.h>

namespace nacelle::config {
namespace {

using program::Program;
using program::Step;
using program::StepKind;

constexpr double kMaxSeconds = 600.0;      // nacelle-rt's longest move
constexpr double kMinMoveSeconds = 0.001;  // nacelle-rt's shortest: two control periods

double seconds(const YamlField& field, bool zero_allowed) {
  return field.number(zero_allowed ? 0.0 : kMinMoveSeconds, kMaxSeconds, "s");
}

Step readMove(const YamlField& node, bool dextar) {
  if (!node.isMap()) node.fail("must be a map {pose: [...], duration: s, profile: name}");
  node.onlyKeys({"pose", "duration", "profile"});
  Step step;
  step.kind = StepKind::kMove;
  const YamlField pose = node.at("pose");
  const std::size_t count = dextar ? 2 : 3;
  if (!pose.present()) pose.fail("missing");
  if (!pose.isList() || pose.size() != count)
    pose.fail(dextar ? "must be [x, y] (m)" : "must be [x, y, theta] (m, m, rad)");
  // Far beyond either robot's reach (ARCHI's rails are under 3 m, DexTAR's links 0.09 m): a
  // program is refused there, not by the move check with an unreadable number.
  for (std::size_t i = 0; i < count; ++i)
    step.pose[static_cast<Eigen::Index>(i)] = pose.at(i).number(-100.0, 100.0, "");
  step.duration = seconds(node.at("duration"), false);
  const YamlField profile_field = node.at("profile");
  if (profile_field.present()) {
    const std::string name = profile_field.text();
    const auto profile = trajectory::parseProfile(name);
    if (!profile)
      profile_field.fail("unknown profile " + inQuotes(name) + " (sine-ramp, cycloidal, quintic)");
    step.profile = *profile;
  }
  return step;
}

}  // namespace

program::Program parseProgram(const std::string& text, const std::string& name,
                              const std::string& robot) {
  // Steps are named "step 3 (move): duration", as a user counts them.
  const YamlFile file(name, text, ": ");
  const YamlField root = file.root();
  if (!root.isMap()) root.fail("not a nacelle-program (expected a YAML map)");
  root.onlyKeys({"format", "version", "robot", "steps", "repeat"});
  const YamlField format = root.at("format");
  if (!format.present() || format.text() != "nacelle-program")
    format.fail("must be nacelle-program (is this a program file?)");
  const YamlField version = root.at("version");
  if (version.number() != kProgramVersion)
    version.fail("version " + shortened(version.text()) + " is not supported (this Nacelle reads " +
                 std::to_string(kProgramVersion) + ")");
  Program program;
  const YamlField robot_field = root.at("robot");
  program.robot = robot_field.text();
  if (program.robot != "archi" && program.robot != "dextar")
    robot_field.fail("unknown robot " + inQuotes(program.robot) + " (archi, dextar)");
  if (!robot.empty() && program.robot != robot)
    robot_field.fail("a program for " + program.robot + ", not for " + robot);
  const bool dextar = program.robot == "dextar";
  const YamlField repeat_field = root.at("repeat");
  if (repeat_field.present()) {
    const double repeat = repeat_field.number();
    if (repeat != std::floor(repeat) || repeat < 1 || repeat > kMaxProgramRepeat)
      repeat_field.fail("must be a whole number in [1, " + std::to_string(kMaxProgramRepeat) +
                        "], got " + shortened(repeat_field.text()));
    program.repeat = static_cast<int>(repeat);
  }
  const YamlField steps = root.at("steps");
  if (!steps.present()) steps.fail("missing");
  if (!steps.isList() || steps.size() == 0) steps.fail("must be a non-empty list");
  if (steps.size() > static_cast<std::size_t>(kMaxProgramSteps))
    steps.fail("more than " + std::to_string(kMaxProgramSteps) + " steps");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string where = "step " + std::to_string(i + 1);
    const YamlField s = steps.at(i).named(where);
    if (!s.isMap() || s.size() != 1)
      s.fail("must be one of {move: …}, {dwell: s}, {strategy: …}, {crossing: {}}");
    const auto [kind, entry] = s.entries().front();
    const YamlField body = entry.named(where + " (" + shortened(kind) + ")");
    if (kind == "move") {
      program.steps.push_back(readMove(body, dextar));
    } else if (kind == "dwell") {
      Step step;
      step.kind = StepKind::kDwell;
      step.duration = seconds(body, true);
      program.steps.push_back(step);
    } else if (kind == "strategy") {
      if (dextar) body.fail("DexTAR has no force distribution: ARCHI programs only");
      if (!body.isMap()) body.fail("must be a map {name: two-arm|min-2|min-inf, blend: s}");
      body.onlyKeys({"name", "blend"});
      Step step;
      step.kind = StepKind::kStrategy;
      const YamlField name_field = body.at("name");
      const std::string strategy = name_field.text();
      const auto parsed = distribution::parseStrategy(strategy);
      if (!parsed)
        name_field.fail("unknown strategy " + inQuotes(strategy) + " (two-arm, min-2, min-inf)");
      step.strategy = *parsed;
      const YamlField blend = body.at("blend");
      if (blend.present()) step.blend = blend.number(0.0, 2.0, "s");
      program.steps.push_back(step);
    } else if (kind == "crossing") {
      if (!dextar) body.fail("the singularity crossing is DexTAR's: DexTAR programs only");
      if (body.present() && !(body.isMap() && body.size() == 0))
        body.fail("takes no settings: write {crossing: {}}");
      Step step;
      step.kind = StepKind::kCrossing;
      program.steps.push_back(step);
    } else {
      s.fail("unknown step " + inQuotes(kind) + " (move, dwell, " +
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
