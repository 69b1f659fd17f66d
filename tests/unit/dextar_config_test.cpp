// SPDX-License-Identifier: GPL-3.0-or-later
// resources/robots/dextar.yaml's simulation.plant: the simulated DexTAR's own parameters, and
// the model's optional viscous friction.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <unistd.h>

#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"

namespace nacelle::config {
namespace {

const std::string kMismatchLine =
    "  mismatch:           {value: 0.05, unit: \"1\", source: assumed}\n";

/// The shipped file with `entries` (lines indented by four) as its simulation.plant:, written
/// to a file of its own; the file's path.
std::filesystem::path withPlant(const std::string& entries, const std::string& model_line = {}) {
  std::ifstream in(defaultRobotConfig("dextar"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::size_t at = text.find(kMismatchLine);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + kMismatchLine.size(), "  plant:\n" + entries);
  if (!model_line.empty()) text.insert(text.find("model:\n") + 7, model_line);
  const auto path = std::filesystem::temp_directory_path() /
                    ("nacelle-dextar-config-test-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& entries) {
  const auto path = withPlant(entries);
  std::string message;
  try {
    loadDextarConfig(path);
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

TEST(DextarConfig, ThePlantsTruthIsSetPerParameterAndPerMotor) {
  const auto path = withPlant(
      "    motor_inertia: {value: [0.015, 0.0139], unit: kg*m^2, source: assumed}\n"
      "    viscous: {value: [0.004, 0.006], unit: N*m*s/rad, source: assumed}\n",
      "  viscous: {value: [0.001, 0.002], unit: N*m*s/rad, source: identified}\n");
  const DextarConfig c = loadDextarConfig(path);
  std::filesystem::remove(path);
  EXPECT_EQ(c.plant.motor_inertia[0], 0.015);
  EXPECT_EQ(c.plant.motor_inertia[1], 0.0139);
  EXPECT_EQ(c.plant.viscous[0], 0.004);
  EXPECT_EQ(c.plant.viscous[1], 0.006);
  // The controller keeps its own model; what the section leaves out is the model × 1.05.
  EXPECT_EQ(c.control.motor_inertia[0], 0.0137);
  EXPECT_EQ(c.control.viscous[1], 0.002);
  EXPECT_DOUBLE_EQ(c.plant.coulomb[1], 0.37 * 1.05);
  EXPECT_DOUBLE_EQ(c.plant.platform_mass, 0.51 * 1.05);
  // The shipped file: no viscous friction in the model (paper eq. 28), so none in the plant.
  const DextarConfig shipped = loadDextarConfig(defaultRobotConfig("dextar"));
  EXPECT_EQ(shipped.control.viscous[0], 0.0);
  EXPECT_EQ(shipped.plant.viscous[1], 0.0);
  EXPECT_DOUBLE_EQ(shipped.plant.motor_inertia[1], 0.0145 * 1.05);
}

TEST(DextarConfig, BadPlantValuesAreRefusedNamingTheKey) {
  struct Case {
    std::string entries, expected;
  };
  const Case cases[] = {
      {"    motor_inertia: {value: [0.015], unit: kg*m^2, source: assumed}\n",
       "simulation.plant.motor_inertia: expected a list of 2"},
      {"    motor_inertia: {value: [0.015, 0], unit: kg*m^2, source: assumed}\n",
       "simulation.plant.motor_inertia[1]"},
      {"    coulomb: {value: [0.3, 4.5], unit: N*m, source: assumed}\n",
       "simulation.plant.coulomb[1]"},
      {"    viscous: {value: [-0.01, 0], unit: N*m*s/rad, source: assumed}\n",
       "simulation.plant.viscous[0]"},
      {"    platform_mass: {value: .nan, unit: kg, source: assumed}\n",
       "simulation.plant.platform_mass: expected a finite number"},
      {"    platform_mass: {value: 0.5, unit: g, source: assumed}\n",
       "simulation.plant.platform_mass.unit: expected unit 'kg'"},
      {"    platform_mas: {value: 0.5, unit: kg, source: assumed}\n",
       "simulation.plant: unknown key 'platform_mas'"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.entries);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "for '" << c.entries << "' got: " << message;
  }
}

}  // namespace
}  // namespace nacelle::config
