// SPDX-License-Identifier: GPL-3.0-or-later
// Loading resources/robots/archi.yaml, and every way a config can be wrong.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/config_value.hpp"
#include "config/resource_paths.hpp"

namespace nacelle::config {
namespace {

std::string shippedText() {
  std::ifstream in(defaultRobotConfig("archi"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The shipped file with `from` replaced by `to` (which must occur), written to a file of its
/// own; the file's path.
std::filesystem::path writeShippedWith(const std::string& from, const std::string& to) {
  std::string text = shippedText();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const auto path = std::filesystem::temp_directory_path() /
                    ("nacelle-config-test-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

/// The shipped file with `from` replaced by `to`, loaded; returns the error.
std::string errorOf(const std::string& from, const std::string& to) {
  const auto path = writeShippedWith(from, to);
  std::string message;
  try {
    loadArchiConfig(path);
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

TEST(ArchiConfig, ShippedFileHasThePaperValues) {
  const archi::ArchiModel m = loadArchiModel(defaultRobotConfig("archi"));
  EXPECT_DOUBLE_EQ(m.arm_length, 0.88);
  EXPECT_DOUBLE_EQ(m.nacelle_half_width, 0.055);
  EXPECT_DOUBLE_EQ(m.carriage_mass, 3.15);
  for (const auto& d : m.drives) {
    EXPECT_DOUBLE_EQ(d.stroke_max - d.stroke_min, 0.9);
    EXPECT_DOUBLE_EQ(d.max_speed, 2.5);
    EXPECT_DOUBLE_EQ(d.max_force, 750.0);
  }
  EXPECT_NEAR(m.min_arm_angle, 10.0 * std::numbers::pi / 180.0, 1e-15);
  const double moving = 4 * m.carriage_mass + m.nacelle_mass + 4 * m.arm_mass;
  EXPECT_NEAR(moving, 15.0, 1.0) << "the paper's moving mass is about 15 kg";
}

TEST(ArchiConfig, ErrorsNameTheKeyAndTheProblem) {
  struct Case {
    std::string from, to, expected;
  };
  const Case cases[] = {
      {"arm_length:         {value: 0.88", "arm_length:         {value: abc",
       "geometry.arm_length: expected a number, got 'abc'"},
      {"arm_length:         {value: 0.88", "arm_length:         {value: .nan",
       "geometry.arm_length: expected a finite number"},
      {"arm_length:         {value: 0.88,  unit: m", "arm_length:         {value: 0.88,  unit: mm",
       "geometry.arm_length.unit: expected unit 'm', got 'mm'"},
      {"  arm_length:", "  arm_lenght:", "geometry.arm_length: missing"},
      {"max_force: {value: 750", "max_force: {value: -750",
       ":23: drives.max_force: expected 1 to 50000 N, got -750"},
      {"version: 1", "version: 2", "version: this Nacelle reads version 1"},
      {"robot: archi", "robot: dextar", "robot: expected 'archi', got 'dextar'"},
      {"[0.05, 1.25, 0.05, 1.25]", "[0.05, 1.25, 0.05]", "drives.stroke_min: expected a list of 4"},
      {"source: paper}", "source: guess}", "source must be 'paper', 'assumed' or 'identified'"},
      {"min_arm_angle: {value: 10", "min_arm_angle: {value: 85", "safety.min_arm_angle"},
      {"working_side:       {value: -1", "working_side:       {value: 0", "working_side: must be"},
      {"geometry:", "geometry: [", "not valid YAML"},
      // A syntax error names the key it is in, not only the line where the parser noticed.
      {"max_speed: {value: 2.5, unit: m/s, source: paper}",
       "max_speed: {value: 2.5, unit: m/s, source: paper", "drives.max_speed: not valid YAML"},
      {"rate:              {value: 2000", "rate:              {value: 1e9",
       "control.rate: expected 100 to 10000 Hz"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.from, c.to);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "for '" << c.to << "' got: " << message;
  }
}

/// The shipped file with `from` replaced by `to`, loaded.
ArchiConfig loadedWith(const std::string& from, const std::string& to) {
  const auto path = writeShippedWith(from, to);
  ArchiConfig c = loadArchiConfig(path);
  std::filesystem::remove(path);
  return c;
}

/// simulation.plant: with `entries` (lines under it, indented by four), inserted after the
/// simulation's mismatch.
std::string plantSection(const std::string& entries) {
  return "  mismatch:            {value: 0.03,   unit: \"1\", source: assumed}\n  plant:\n" +
         entries;
}
const std::string kMismatchLine =
    "  mismatch:            {value: 0.03,   unit: \"1\", source: assumed}\n";

TEST(ArchiConfig, ThePlantsTruthIsSetPerParameterAndPerDrive) {
  const ArchiConfig c = loadedWith(
      kMismatchLine,
      plantSection("    masses:\n"
                   "      carriage_mass: {value: [3.0, 3.3, 3.1, 3.5], unit: kg, source: assumed}\n"
                   "      nacelle_inertia: {value: 0.02, unit: kg*m^2, source: assumed}\n"
                   "    friction:\n"
                   "      coulomb: {value: [5, 7, 6, 8], unit: N, source: assumed}\n"
                   "    drives:\n"
                   "      force_gain: {value: [1.0, 0.97, 1.02, 1.0], unit: \"1\", source: "
                   "assumed}\n"));
  const plant::ArchiPlantTruth t = plant::plantTruth(c.model, c.plant);
  EXPECT_EQ(t.carriage_mass, archi::DriveVector(3.0, 3.3, 3.1, 3.5));
  EXPECT_DOUBLE_EQ(t.nacelle_inertia, 0.02);
  EXPECT_EQ(t.coulomb_friction, archi::DriveVector(5, 7, 6, 8));
  EXPECT_EQ(t.force_gain, archi::DriveVector(1.0, 0.97, 1.02, 1.0));
  // What the section leaves out is the model's times the mismatch, as without it.
  EXPECT_DOUBLE_EQ(t.nacelle_mass, c.model.nacelle_mass * 1.03);
  EXPECT_EQ(t.viscous_friction, archi::DriveVector::Constant(c.model.viscous_friction * 1.03));
  // And the shipped file (no section): every drive alike, gains 1.
  const ArchiConfig shipped = loadArchiConfig(defaultRobotConfig("archi"));
  const plant::ArchiPlantTruth s = plant::plantTruth(shipped.model, shipped.plant);
  EXPECT_EQ(s.carriage_mass, archi::DriveVector::Constant(shipped.model.carriage_mass * 1.03));
  EXPECT_EQ(s.force_gain, archi::DriveVector::Ones());
}

TEST(ArchiConfig, BadPlantValuesAreRefusedNamingTheKey) {
  struct Case {
    std::string entries, expected;
  };
  const Case cases[] = {
      {"    masses:\n      carriage_mass: {value: [3, 3, 3], unit: kg, source: assumed}\n",
       "simulation.plant.masses.carriage_mass: expected a list of 4"},
      {"    masses:\n      carriage_mass: {value: [3, -3, 3, 3], unit: kg, source: assumed}\n",
       "simulation.plant.masses.carriage_mass"},
      {"    masses:\n      nacelle_mass: {value: .nan, unit: kg, source: assumed}\n",
       "simulation.plant.masses.nacelle_mass: expected a finite number"},
      {"    masses:\n      arm_mass: {value: -0.1, unit: kg, source: assumed}\n",
       "simulation.plant.masses.arm_mass: expected 0 to 500 kg"},
      {"    friction:\n      coulomb: {value: [6, 6, 6, 400], unit: N, source: assumed}\n",
       "simulation.plant.friction.coulomb"},
      {"    friction:\n      viscous: {value: 8, unit: N*s/m, source: assumed}\n",
       "simulation.plant.friction.viscous: expected a list of 4"},
      {"    drives:\n      force_gain: {value: [1, 1, 1, 3], unit: \"1\", source: assumed}\n",
       "simulation.plant.drives.force_gain"},
      {"    masses:\n      carriage_mas: {value: [3, 3, 3, 3], unit: kg, source: assumed}\n",
       "simulation.plant.masses: unknown key 'carriage_mas'"},
      {"    mass:\n      carriage_mass: {value: [3, 3, 3, 3], unit: kg, source: assumed}\n",
       "simulation.plant: unknown key 'mass'"},
      // The end stop must still be resolved on the plant's lightest carriage.
      {"    masses:\n      carriage_mass: {value: [3, 3, 3, 0.05], unit: kg, source: assumed}\n",
       "simulation.end_stop_stiffness: too stiff"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(kMismatchLine, plantSection(c.entries));
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "for '" << c.entries << "' got: " << message;
  }
  // Offsets up to 5 mm, not beyond.
  EXPECT_EQ(loadedWith("[20.0e-6, -10.0e-6, 15.0e-6, -5.0e-6]", "[5.0e-3, -5.0e-3, 2.0e-3, 0]")
                .plant.drive_offsets,
            archi::DriveVector(5e-3, -5e-3, 2e-3, 0));
  EXPECT_NE(errorOf("[20.0e-6, -10.0e-6, 15.0e-6, -5.0e-6]", "[5.1e-3, 0, 0, 0]")
                .find("simulation.drive_offsets"),
            std::string::npos);
}

TEST(ArchiConfig, TheHardwareSectionChoosesTheBackendAndCalibratesEachDrive) {
  const ArchiConfig shipped = loadArchiConfig(defaultRobotConfig("archi"));
  EXPECT_EQ(shipped.hardware.backend, DriveBackend::kSimulated);
  EXPECT_EQ(shipped.hardware.position_scale, std::vector<double>(4, 1.0));
  EXPECT_EQ(shipped.hardware.position_offset, std::vector<double>(4, 0.0));
  EXPECT_EQ(shipped.hardware.command_scale, std::vector<double>(4, 1.0));
  // A lab's robot: through HAL, drive 3 mounted the other way round, offsets from homing.
  const ArchiConfig lab =
      loadedWith("  backend: sim\n  position_scale:  {value: [1, 1, 1, 1]",
                 "  backend: hal\n  position_scale:  {value: [1e-6, 1e-6, -1e-6, 1e-6]");
  EXPECT_EQ(lab.hardware.backend, DriveBackend::kHal);
  EXPECT_EQ(lab.hardware.position_scale, (std::vector<double>{1e-6, 1e-6, -1e-6, 1e-6}));
  EXPECT_EQ(shipped.hardware.commissioning, 0.0) << "the simulation starts out of the mode";
  // A newly wired robot starts in commissioning mode at the share its config gives.
  const ArchiConfig first_power_up =
      loadedWith("  backend: sim\n",
                 "  backend: hal\n  commissioning: {value: 0.1, unit: \"1\", "
                 "source: assumed}\n");
  EXPECT_DOUBLE_EQ(first_power_up.hardware.commissioning, 0.1);
  // Without the section: simulated, neutral calibration (the configs of earlier versions).
  std::string text = shippedText();
  text.erase(text.find("\nhardware:"));
  const auto path = std::filesystem::temp_directory_path() /
                    ("nacelle-config-test-old-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  const ArchiConfig old = loadArchiConfig(path);
  std::filesystem::remove(path);
  EXPECT_EQ(old.hardware.backend, DriveBackend::kSimulated);
  EXPECT_EQ(old.hardware.command_scale, std::vector<double>(4, 1.0));
  // Every bad value named with its line.
  struct Case {
    std::string from, to, expected;
  };
  const Case cases[] = {
      {"  backend: sim", "  backend: mesa", "hardware.backend: expected sim or hal, got 'mesa'"},
      {"  backend: sim", "  backend: [sim]", "hardware.backend: expected a word"},
      {"  backend: sim\n",
       "  backend: sim\n  commissioning: {value: 10, unit: \"1\", source: assumed}\n",
       "hardware.commissioning: expected 0 to 1"},
      {"  backend: sim\n", "  backend: sim\n  homing: switches\n",
       "hardware.homing: switches: one carriage cannot move alone"},
      {"  backend: sim\n", "  backend: sim\n  homing: magnets\n", "hardware.homing: expected"},
      {"command_scale:   {value: [1, 1, 1, 1]", "command_scale:   {value: [1, 0, 1, 1]",
       "hardware.command_scale: drive 2's scale is 0"},
      {"position_scale:  {value: [1, 1, 1, 1]", "position_scale:  {value: [1, 1, 1]",
       "hardware.position_scale: expected a list of 4"},
      {"unit: unit/N,", "unit: V/N,", "hardware.command_scale.unit: expected unit 'unit/N'"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.from, c.to);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "for '" << c.to << "' got: " << message;
  }
}

TEST(ArchiConfig, ADirectoryOrAnEmptyNameIsAClearError) {
  for (const auto& [path, words] :
       {std::pair<std::string, std::string>{"/tmp", "not a regular file"}, {"", "empty name"}}) {
    try {
      loadArchiModel(path);
      FAIL() << "expected ConfigError for '" << path << "'";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
}

TEST(ArchiConfig, MissingFileIsAClearError) {
  try {
    loadArchiModel("/nonexistent/archi.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/archi.yaml: no such file"),
              std::string::npos);
  }
}

/// The error of loading the shipped file under `overrides`, "" if it loads.
std::string overrideError(std::vector<ConfigOverride> overrides) {
  ConfigDocument doc(defaultRobotConfig("archi"), "archi");
  doc.setOverrides(std::move(overrides));
  try {
    readArchiConfig(doc);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(ArchiConfig, AStudysValuesStandInForTheFilesCheckedAsTheFilesAre) {
  ConfigDocument doc(defaultRobotConfig("archi"), "archi");
  doc.setOverrides({{"control.natural_frequency", 0, 30.0, "Hz", "s.yaml:3: f"},
                    {"safety.min_arm_angle", 0, 12.0, "deg", "s.yaml:4: a"},
                    {"simulation.drive_offsets", 2, -0.001, "m", "s.yaml:5: o"},
                    // A key the file lacks (the plant's own carriages): one value for all four.
                    {"simulation.plant.masses.carriage_mass", 0, 3.5, "kg", "s.yaml:6: m"}});
  const ArchiConfig c = readArchiConfig(doc);
  EXPECT_DOUBLE_EQ(c.control.natural_frequency, 30.0);
  EXPECT_NEAR(c.model.min_arm_angle, 12.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(c.plant.drive_offsets[1], -0.001);
  EXPECT_DOUBLE_EQ(c.plant.drive_offsets[0], 20.0e-6);  // the file's, left alone
  ASSERT_TRUE(c.plant.values.carriage_mass.has_value());
  EXPECT_EQ(*c.plant.values.carriage_mass, archi::DriveVector::Constant(3.5));
  // The same document without them reads the file again.
  doc.setOverrides({});
  EXPECT_DOUBLE_EQ(readArchiConfig(doc).control.natural_frequency, 25.0);
  EXPECT_FALSE(readArchiConfig(doc).plant.values.carriage_mass.has_value());

  struct Case {
    ConfigOverride value;
    const char* words;
  };
  const Case refused[] = {
      {{"control.natural_frequency", 0, 200.0, "Hz", "s.yaml:3: f"},
       "s.yaml:3: f: expected 5 to 60 Hz, got 200"},
      {{"control.natural_frequency", 0, 30.0, "rad/s", "s.yaml:3: f"},
       "s.yaml:3: f: expected unit 'Hz'"},
      {{"control.natural_frequncy", 0, 30.0, "Hz", "s.yaml:3: f"}, "s.yaml:3: f: is not a number"},
      {{"simulation.drive_offsets", 5, 0.0, "m", "s.yaml:3: o"}, "has 4 elements"},
      {{"control.natural_frequency", 1, 30.0, "Hz", "s.yaml:3: f"}, "is one number, not a list"},
      {{"geometry.working_side", 0, 1.0, "1", "s.yaml:3: w"}, "is a sign"},
      {{"hardware.backend", 0, 1.0, "1", "s.yaml:3: b"}, "is a word, not a number"},
      {{"simulation.substeps", 0, 2.5, "1", "s.yaml:3: n"}, "expected a whole number, got 2.5"},
      // A rule across keys says which of the study's values broke it.
      {{"drives.max_force", 0, 10.0, "N", "s.yaml:3: F"},
       "must be below half of drives.max_force (with the study's drives.max_force = 10 N)"},
  };
  for (const Case& r : refused) {
    const std::string error = overrideError({r.value});
    EXPECT_NE(error.find(r.words), std::string::npos) << r.value.key << ": " << error;
  }
}

}  // namespace
}  // namespace nacelle::config
