// SPDX-License-Identifier: GPL-3.0-or-later
// Trajectory programs on disk: the shipped examples load; every bad field is refused with the
// file, the step and the key; a program for the other robot is refused; what is written back
// reads back the same.
#include <gtest/gtest.h>

#include <fstream>

#include "config/program_file.hpp"
#include "config/resource_paths.hpp"

namespace nacelle::config {
namespace {

using program::StepKind;

std::string archiProgram(const std::string& steps, const std::string& extra = "") {
  return "format: nacelle-program\nversion: 1\nrobot: archi\n" + extra + "steps:\n" + steps;
}

std::string refusal(const std::string& text, const std::string& robot = "") {
  try {
    parseProgram(text, "p.yaml", robot);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ProgramFile, TheShippedExamplesLoad) {
  const program::Program archi =
      loadProgram(resourceDir() / "programs" / "archi-pick-and-back.yaml", "archi");
  EXPECT_EQ(archi.robot, "archi");
  ASSERT_EQ(archi.steps.size(), 6u);
  EXPECT_EQ(archi.steps[0].kind, StepKind::kMove);
  EXPECT_DOUBLE_EQ(archi.steps[0].pose.z(), 0.3);
  EXPECT_EQ(archi.steps[1].kind, StepKind::kDwell);
  EXPECT_EQ(archi.steps[3].kind, StepKind::kStrategy);
  EXPECT_EQ(archi.steps[3].strategy, distribution::Strategy::kMinInfinityNorm);
  EXPECT_EQ(archi.steps[4].profile, trajectory::ProfileKind::kQuintic);
  EXPECT_EQ(archi.repeat, 2);
  const program::Program dextar =
      loadProgram(resourceDir() / "programs" / "dextar-cross-and-back.yaml", "dextar");
  EXPECT_EQ(dextar.steps[1].kind, StepKind::kCrossing);
  EXPECT_DOUBLE_EQ(dextar.steps[0].pose.y(), 0.15);
}

TEST(ProgramFile, EveryBadFieldIsRefusedWithItsPlace) {
  struct Case {
    std::string text, expected;
  };
  const std::string move = "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n";
  const Case cases[] = {
      {"format: nacelle-robot\nversion: 1\nrobot: archi\nsteps:\n" + move, "p.yaml:1: format:"},
      {"format: nacelle-program\nversion: 2\nrobot: archi\nsteps:\n" + move,
       "p.yaml:2: version: version 2 is not supported"},
      {"format: nacelle-program\nversion: 1\nrobot: scara\nsteps:\n" + move,
       "robot: unknown robot 'scara'"},
      {"format: nacelle-program\nversion: 1\nrobot: archi\n", "steps: missing"},
      {archiProgram("  []\n"), "steps: must be a non-empty list"},
      {archiProgram(move + "  - move: {pose: [1.2, -0.6], duration: 0.8}\n"),
       "p.yaml:6: step 2 (move): pose: must be [x, y, theta]"},
      {archiProgram(move + move + "  - move: {pose: [1.2, -0.6, 0.3], duration: -1}\n"),
       "p.yaml:7: step 3 (move): duration: expected 0.001 to 600 s, got -1"},
      {archiProgram("  - move: {pose: [1.2, abc, 0.3], duration: 0.8}\n"),
       "step 1 (move): pose[1]: expected a number, got 'abc'"},
      {archiProgram("  - move: {pose: [1.2, .nan, 0.3], duration: 0.8}\n"),
       "step 1 (move): pose[1]: expected a finite number, got '.nan'"},
      {archiProgram("  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8, profile: jerky}\n"),
       "step 1 (move): profile: unknown profile 'jerky'"},
      {archiProgram("  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8, speed: 2}\n"),
       "step 1 (move): unknown key 'speed'"},
      {archiProgram("  - dwell: 700\n"), "step 1 (dwell): expected 0 to 600 s, got 700"},
      {archiProgram("  - strategy: {name: min-3}\n"), "step 1 (strategy): name: unknown strategy"},
      {archiProgram("  - strategy: {name: min-2, blend: 5}\n"),
       "step 1 (strategy): blend: expected 0 to 2 s, got 5"},
      {archiProgram("  - crossing: {}\n"),
       "step 1 (crossing): the singularity crossing is DexTAR's"},
      {archiProgram("  - jump: 1\n"), "step 1: unknown step 'jump'"},
      {archiProgram("  - {move: {pose: [1, 1, 1], duration: 1}, dwell: 1}\n"),
       "step 1: must be one of"},
      {archiProgram(move, "repeat: 1.5\n"), "repeat: must be a whole number"},
      {archiProgram(move, "repeat: 0\n"), "repeat: must be a whole number"},
      {archiProgram(move, "speed: 3\n"), "unknown key 'speed'"},
      {"format: nacelle-program\nversion: 1\nrobot: dextar\nsteps:\n"
       "  - strategy: {name: min-2}\n",
       "step 1 (strategy): DexTAR has no force distribution"},
      {"steps: [unclosed\n", "not valid YAML"},
  };
  for (const Case& c : cases) {
    const std::string why = refusal(c.text);
    EXPECT_NE(why.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << why << "' for:\n"
        << c.text;
  }
}

TEST(ProgramFile, AProgramForTheOtherRobotIsRefused) {
  const std::string dextar =
      "format: nacelle-program\nversion: 1\nrobot: dextar\nsteps:\n"
      "  - move: {pose: [0.0, 0.15], duration: 0.5}\n";
  EXPECT_EQ(refusal(dextar, "dextar"), "accepted");
  EXPECT_NE(refusal(dextar, "archi").find("robot: a program for dextar, not for archi"),
            std::string::npos);
}

TEST(ProgramFile, AFolderOrAMissingFileIsNamed) {
  EXPECT_THROW(loadProgram(resourceDir()), ConfigError);
  try {
    loadProgram("/nonexistent/prog.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/prog.yaml: no such file"),
              std::string::npos);
  }
}

TEST(ProgramFile, WrittenBackItReadsTheSame) {
  for (const char* name : {"archi-pick-and-back.yaml", "dextar-cross-and-back.yaml"}) {
    const program::Program original = loadProgram(resourceDir() / "programs" / name);
    const program::Program again = parseProgram(programYaml(original), "again.yaml");
    ASSERT_EQ(again.steps.size(), original.steps.size()) << name;
    EXPECT_EQ(again.robot, original.robot);
    EXPECT_EQ(again.repeat, original.repeat);
    for (std::size_t i = 0; i < original.steps.size(); ++i) {
      const program::Step &a = original.steps[i], &b = again.steps[i];
      EXPECT_EQ(a.kind, b.kind) << name << " step " << i + 1;
      EXPECT_EQ(a.pose, b.pose) << name << " step " << i + 1;
      EXPECT_EQ(a.duration, b.duration);
      EXPECT_EQ(a.profile, b.profile);
      EXPECT_EQ(a.strategy, b.strategy);
      EXPECT_EQ(a.blend, b.blend);
    }
  }
}

}  // namespace
}  // namespace nacelle::config
