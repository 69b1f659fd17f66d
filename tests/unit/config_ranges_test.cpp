// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 24, items 1 and 9: every config value has a physical range checked on load, with its
// key and line named; what yaml-cpp would let through silently (a key given twice, an alias, a
// second document) or throw unnamed (a map where a text belongs, nesting beyond its depth
// guard) is refused with the file, the line and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "config/yaml_reader.hpp"
#include "support/fuzz_corpus.hpp"

namespace nacelle::config {
namespace {

using nacelle::testing::readWholeFile;

/// The shipped `robot` config with `from` (which must occur once) replaced by `to`, loaded;
/// the refusal, or "loaded".
std::string refusal(const std::string& robot, const std::string& from, const std::string& to) {
  std::string text = readWholeFile(defaultRobotConfig(robot).string());
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from << " occurs twice";
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), to);
  const std::string file =
      ::testing::TempDir() + "nacelle-ranges-" + std::to_string(::getpid()) + "-" + robot + ".yaml";
  std::ofstream(file, std::ios::binary) << text;
  std::string message = "loaded";
  try {
    if (robot == "archi")
      loadArchiConfig(file);
    else
      loadDextarConfig(file);
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(file);
  // Messages name the place the user must edit, with the line, as a compiler does.
  if (message != "loaded") {
    EXPECT_EQ(message.rfind(file + ":", 0), 0u) << message;
  }
  return message;
}

struct Case {
  std::string from, to, expected;
};

void expectAll(const std::string& robot, const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const std::string why = refusal(robot, c.from, c.to);
    EXPECT_NE(why.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' for '" << c.to << "', got: " << why;
  }
}

TEST(ConfigRanges, TheShippedConfigsLoad) {
  EXPECT_NO_THROW(loadArchiConfig(defaultRobotConfig("archi")));
  EXPECT_NO_THROW(loadDextarConfig(defaultRobotConfig("dextar")));
}

TEST(ConfigRanges, TheIssuesArchiValuesAreRefusedByKeyAndLine) {
  expectAll(
      "archi",
      {// The one that started nacelle-rt in a fault nothing could clear.
       {"arm_length:         {value: 0.88", "arm_length:         {value: 9223372036854775808",
        ":11: geometry.arm_length: expected 0.05 to 5 m, got 9223372036854775808"},
       {"max_force: {value: 750", "max_force: {value: 7.5e11",
        ":23: drives.max_force: expected 1 to 50000 N, got 7.5e11"},
       {"damping_ratio:     {value: 1.0", "damping_ratio:     {value: 1e-9",
        ":51: control.damping_ratio: expected 0.5 to 2, got 1e-9"},
       {"nacelle_half_width: {value: 0.055", "nacelle_half_width: {value: 5.5e-11",
        ":13: geometry.nacelle_half_width: expected 0.005 to 1 m, got 5.5e-11"},
       {"[0.05, 1.25, 0.05, 1.25]", "[0.05, 9.2e18, 0.05, 1.25]",
        ":21: drives.stroke_min[1]: expected -10 to 10 m, got 9.2e18"},
       {"[20.0e-6, -10.0e-6, 15.0e-6, -5.0e-6]", "[20.0e-6, -10.0e-6, 9.2e18, -5.0e-6]",
        ":75: simulation.drive_offsets[2]: expected -0.005 to 0.005 m, got 9.2e18"},
       {"natural_frequency: {value: 25.0", "natural_frequency: {value: 0.01",
        "control.natural_frequency: expected 5 to 60 Hz"},
       {"min_arm_angle: {value: 10", "min_arm_angle: {value: 0.0001",
        "safety.min_arm_angle: expected 1 to 89 deg, got 0.0001"},
       {"coulomb: {value: 6.0", "coulomb: {value: 600", "friction.coulomb: must be below half"},
       {"substeps:            {value: 1,", "substeps:            {value: 1.5,",
        "simulation.substeps: expected a whole number"},
       {"end_stop_stiffness:  {value: 1.0e6", "end_stop_stiffness:  {value: 1.0e8",
        "simulation.end_stop_stiffness: too stiff for the simulation step"},
       {"strategy_blend:    {value: 0.05", "strategy_blend:    {value: 1e300",
        "control.strategy_blend: expected 0 to 2 s"},
       // A number below the smallest double is zero, and zero is out of range here.
       {"carriage_mass:   {value: 3.15", "carriage_mass:   {value: 1e-400",
        "masses.carriage_mass: expected 0.01 to 500 kg, got 1e-400"},
       {"carriage_mass:   {value: 3.15", "carriage_mass:   {value: 1e400",
        "masses.carriage_mass: expected a number of a sane size"}});
}

TEST(ConfigRanges, DextarValuesAreRefusedByKeyAndLine) {
  expectAll(
      "dextar",
      {{"base:        {value: 0.118", "base:        {value: 1e9",
        "geometry.base: expected 0.01 to 2 m"},
       {"torque_limit:  {value: 8.0", "torque_limit:  {value: 7.5e11",
        "model.torque_limit: expected 0.01 to 1000 N*m"},
       {"damping_ratio:     {value: 1.0", "damping_ratio:     {value: 1e-9",
        "control.damping_ratio: expected 0.5 to 2, got 1e-9"},
       {"[0.0137, 0.0145]", "[0.0137, -1]", "model.motor_inertia[1]: expected 1e-05 to 10"},
       {"[1, -1]", "[1, 0]", "geometry.working_mode[1]: must be -1 or 1, got 0"},
       {"encoder_resolution: {value: 2.3968e-5", "encoder_resolution: {value: 3",
        "simulation.encoder_resolution: expected 0 to 0.01 rad"},
       // Each term in range, together too stiff to simulate in real time.
       {"distal_link_axial:     {value: 5.75e7", "distal_link_axial:     {value: 1e12", "loaded"},
       {"platform_mass: {value: 0.51", "platform_mass: {value: 0.05", "loaded"},
       // A 1 g platform on the shipped chains: a mode of 7 kHz, 140 sub-steps a cycle.
       {"platform_mass: {value: 0.51", "platform_mass: {value: 0.001",
        "loop_stiffness.distal_link_axial: the chains' stiffness"}});
  // Switch homing's keys, and the simulated lab's switches.
  const std::string switches =
      "  backend: sim\n  homing: switches\n"
      "  home_switch_position: {value: [1.9, 1.2], unit: rad, source: assumed}\n"
      "  home_search_velocity: {value: [0.2, -0.2], unit: rad/s, source: assumed}\n";
  expectAll("dextar",
            {{"  backend: sim\n", "  backend: sim\n  homing: switches\n",
              "hardware.homing: switches needs hardware.home_switch_position"},
             {"  backend: sim\n", switches, "loaded"},
             {"  backend: sim\n", switches + "  home_use_index: true\n", "loaded"},
             {"  backend: sim\n", switches + "  home_use_index: maybe\n",
              "hardware.home_use_index: expected false or true"},
             {"  backend: sim\n", "  backend: sim\n  home_final_move: false\n",
              "hardware.home_final_move: applies to hardware.homing: switches only"},
             {"  backend: sim\n",
              "  backend: sim\n  homing: switches\n"
              "  home_switch_position: {value: [1.9, 1.2], unit: rad, source: assumed}\n"
              "  home_search_velocity: {value: [0.2, 0], unit: rad/s, source: assumed}\n",
              "hardware.home_search_velocity: 2: 0 never reaches the switch"},
             {"simulation:\n",
              "simulation:\n  home_switch_at: {value: [1.9], unit: rad, source: assumed}\n",
              "simulation.home_switch_at: expected a list of 2"},
             {"simulation:\n",
              "simulation:\n  index_at: {value: [1.9, .nan], unit: rad, source: assumed}\n",
              "simulation.index_at"}});
  // All six terms at the top of their range: the plant would need thousands of sub-steps a
  // cycle.
  std::string text = readWholeFile(defaultRobotConfig("dextar").string());
  for (const char* stiff : {"5.75e7", "2.0e7", "2.0e7", "1.71e6", "2.8e6", "5.0e7"})
    text.replace(text.find(stiff), std::string(stiff).size(), "1e12");
  const std::string file = ::testing::TempDir() + "nacelle-ranges-stiff.yaml";
  std::ofstream(file) << text;
  try {
    loadDextarConfig(file);
    ADD_FAILURE() << "a loop of 1.7e11 N/m accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("too high for the mass and inertias"), std::string::npos)
        << e.what();
  }
}

TEST(ConfigRanges, WhatYamlCppWouldAcceptSilentlyIsRefusedWithItsLine) {
  expectAll(
      "archi",
      {// yaml-cpp keeps both; every lookup would find the first, the edit would be lost.
       {"  carriage_mass:   {value: 3.15, unit: kg, source: paper}\n",
        "  carriage_mass:   {value: 3.15, unit: kg, source: paper}\n"
        "  carriage_mass:   {value: 4, unit: kg, source: paper}\n",
        ":27: masses.carriage_mass: given twice (first at line 26)"},
       {"{value: 0.88,  unit: m, source: paper}", "{value: 0.88, value: 1, unit: m}",
        ":11: geometry.arm_length.value: given twice"},
       {"arm_length:         {value: 0.88", "arm_length:         {value: &a [*a]",
        ":11: geometry.arm_length.value[0]: aliases (*name) are not accepted"},
       {"format: nacelle-robot", "format: nacelle-robot\n---\nformat: nacelle-robot",
        ":7: more than one YAML document"},
       {"{value: 0.88,  unit: m, source: paper}", "{value: 0.88, unit: m, source: paper, x: 1}",
        ":11: geometry.arm_length: unknown key 'x'"},
       {"{value: 0.88,  unit: m, source: paper}", "{value: 0.88, {a: 1}: 2}",
        ":11: geometry.arm_length: a key must be a word"}});
  // What yaml-cpp throws by itself is named with the file and the line too.
  expectAll("archi",
            {{"arm_length:         {value: 0.88",
              "arm_length:         {value: " + nacelle::testing::detail::nested(3000, false),
              ":11: geometry.arm_length.value"},
             {"arm_length:         {value: 0.88",
              "arm_length:         {value: " + nacelle::testing::detail::nested(3000, false),
              "nested more than 32 levels deep"},
             {"arm_length:         {value: 0.88", "arm_length:         {value: [1, {a: 1}]",
              ":11: geometry.arm_length: expected a number, got a list"},
             {"geometry:\n", "geometry: [\n", "not valid YAML"}});
}

TEST(ConfigRanges, WhatIsEchoedIsShortAndPrintable) {
  const std::string huge(100000, 'x');
  const std::string why =
      refusal("archi", "source: assumed}   # amplifier", "source: " + huge + "}   #");
  EXPECT_NE(why.find("source must be 'paper', 'assumed' or 'identified', got 'xxxx"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("(100000 characters)"), std::string::npos) << why.substr(0, 300);
  EXPECT_LT(why.size(), 400u);
  const std::string bad = refusal("archi", "unit: m/s", "unit: m\xB6\xFF/s");
  EXPECT_NE(bad.find("expected unit 'm/s', got 'm\\xB6\\xFF/s'"), std::string::npos) << bad;
  EXPECT_EQ(printable("caf\xC3\xA9 \xE2\x86\x92 \xC0\xAF\xED\xA0\x80\t"),
            "caf\xC3\xA9 \xE2\x86\x92 \\xC0\\xAF\\xED\\xA0\\x80\\x09");
}

TEST(ConfigRanges, ProgramsAreRefusedByLineAndStepToo) {
  const auto why = [](const std::string& text) {
    try {
      parseProgram(text, "p.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  const std::string head = "format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n";
  EXPECT_NE(why(head + "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8, duration: 1}\n")
                .find("p.yaml:5: steps[0]: move: duration: given twice"),
            std::string::npos);
  EXPECT_NE(why(head + "  - move: {pose: [1.2, {a: 1}, 0.3], duration: 0.8}\n")
                .find("p.yaml:5: step 1 (move): pose[1]: expected a number, got a mapping"),
            std::string::npos);
  EXPECT_NE(why(head + "  - move: {pose: [1.2, -0.6, 1e300], duration: 0.8}\n")
                .find("p.yaml:5: step 1 (move): pose[2]: expected -100 to 100, got 1e300"),
            std::string::npos);
  EXPECT_NE(why(head + "  - dwell: [1]\n").find("p.yaml:5: step 1 (dwell): expected a number"),
            std::string::npos);
  EXPECT_NE(why(head + "  - strategy: {name: [min-2]}\n")
                .find("p.yaml:5: step 1 (strategy): name: expected a text, got a list"),
            std::string::npos);
  EXPECT_NE(
      why("format: nacelle-program\nversion: [1]\n").find("p.yaml:2: version: expected a number"),
      std::string::npos);
}

}  // namespace
}  // namespace nacelle::config
